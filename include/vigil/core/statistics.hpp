// Image statistics of Sect. 3.1: mean (Eq. 3.2), variance and standard deviation (Eq. 3.3),
// histogram and mode; the hybrid mean/mode intensity of Eq. 5.1.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI {

/// 256-bin histogram of an 8-bit grey view: bin v counts the pixels of value v.
using histogram256 = std::array<std::uint64_t, 256>;

[[nodiscard]] constexpr histogram256 histogram(image_view<const gray8> view) {
    histogram256 bins{};
    for (int y = 0; y < view.height(); ++y) {
        const gray8* row = view.row_ptr(y);
        for (int x = 0; x < view.width(); ++x) ++bins[row[x]];
    }
    return bins;
}
[[nodiscard]] constexpr histogram256 histogram(image_view<const gray8> view, const rect<int>& r) {
    return histogram(sub(view, r));
}

/// Mode (Sect. 3.1): the most frequent value; among equally frequent values the smallest.
/// Throws vigil::error for an empty histogram.
[[nodiscard]] constexpr int mode(const histogram256& bins) {
    int best = -1;
    std::uint64_t count = 0;
    for (int v = 0; v < 256; ++v)
        if (bins[static_cast<std::size_t>(v)] > count) count = bins[static_cast<std::size_t>(v)], best = v;
    if (best < 0) fail("mode: empty histogram (no pixels)");
    return best;
}
[[nodiscard]] constexpr int mode(image_view<const gray8> view) { return mode(histogram(view)); }

/// Mean and (population) variance of a view, Eq. 3.2-3.3. Throws vigil::error for an empty view.
struct mean_variance {
    double mean = 0;
    double variance = 0;
    [[nodiscard]] double standard_deviation() const { return std::sqrt(variance); }
};

template <class T>
[[nodiscard]] constexpr mean_variance statistics(image_view<const T> view) {
    require_non_empty(view, "statistics");
    // Two passes: the mean first, then squared deviations, which is stable for float images.
    double total = 0;
    for (int y = 0; y < view.height(); ++y)
        for (int x = 0; x < view.width(); ++x) total += static_cast<double>(view.row_ptr(y)[x]);
    const double n = static_cast<double>(view.width()) * view.height();
    const double m = total / n;
    double squares = 0;
    for (int y = 0; y < view.height(); ++y)
        for (int x = 0; x < view.width(); ++x) {
            const double d = static_cast<double>(view.row_ptr(y)[x]) - m;
            squares += d * d;
        }
    return {m, squares / n};
}
template <class T>
[[nodiscard]] constexpr mean_variance statistics(image_view<T> view) { return statistics(image_view<const T>(view)); }
template <class T>
[[nodiscard]] constexpr mean_variance statistics(image_view<const T> view, const rect<int>& r) {
    return statistics(sub(view, r));
}

/// statistics of an owning image.
template <class T>
[[nodiscard]] mean_variance statistics(const image<T>& img) { return statistics(img.cview()); }

template <readable_image V>
[[nodiscard]] constexpr double mean(const V& view) { return statistics(as_const_view(view)).mean; }
template <readable_image V>
[[nodiscard]] constexpr double variance(const V& view) { return statistics(as_const_view(view)).variance; }
template <readable_image V>
[[nodiscard]] double standard_deviation(const V& view) { return statistics(as_const_view(view)).standard_deviation(); }

/// The book's weight of the mode in the hybrid intensity, Eq. 5.1: "alpha = 0.66 assumes a double
/// importance of mode intensity compared to mean intensity" (Sect. 5.5.2).
inline constexpr double hybrid_alpha = 0.66;

/// alpha * Mo(R) + (1 - alpha) * mean(R) for one region R: one half of Eq. 5.1.
[[nodiscard]] constexpr double hybrid_intensity(image_view<const gray8> region, double alpha = hybrid_alpha) {
    require_non_empty(region, "hybrid_intensity");
    if (!(alpha >= 0.0 && alpha <= 1.0)) fail("hybrid_intensity: alpha must lie in [0, 1]");
    const histogram256 bins = histogram(region);
    double total = 0;
    for (int v = 0; v < 256; ++v) total += static_cast<double>(bins[static_cast<std::size_t>(v)]) * v;
    const double m = total / (static_cast<double>(region.width()) * region.height());
    return alpha * mode(bins) + (1.0 - alpha) * m;
}

/// Eq. 5.1: the hybrid intensity of an eye side from its cheek region C and forehead region F,
/// I(alpha) = 1/2 [alpha Mo(C) + (1-alpha)/m sum C_i + alpha Mo(F) + (1-alpha)/n sum F_j].
[[nodiscard]] constexpr double hybrid_intensity(image_view<const gray8> cheek, image_view<const gray8> forehead,
                                                double alpha = hybrid_alpha) {
    return 0.5 * (hybrid_intensity(cheek, alpha) + hybrid_intensity(forehead, alpha));
}
[[nodiscard]] constexpr double hybrid_intensity(image_view<const gray8> image, const rect<int>& cheek,
                                                const rect<int>& forehead, double alpha = hybrid_alpha) {
    return hybrid_intensity(sub(image, cheek), sub(image, forehead), alpha);
}

}  // namespace vigil::inline VIGIL_ABI
