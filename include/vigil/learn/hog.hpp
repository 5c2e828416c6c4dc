// The histogram of oriented gradients, Sect. 4.2.2 (Dalal & Triggs 2005): central-difference
// gradients (Eq. 4.10-4.12), 9 unsigned orientation bins with bilinear votes, 8x8 cells, 2x2-cell
// blocks with 50% overlap, block normalisation; 3,780 values for a 64x128 window.
// hog_parameters::book() is the book's description (plain L2, no spatial or Gaussian weighting);
// hog_parameters::opencv() reproduces cv::HOGDescriptor (L2-Hys, Gaussian block window, votes
// interpolated between the cells of a block, OpenCV's polynomial atan2).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace vigil::inline VIGIL_ABI {

/// Block normalisation.
enum class hog_block_norm {
    l2,      ///< the book: divide the block's 36 values by their Euclidean length (a unit vector)
    l2_hys,  ///< Dalal-Triggs L2-Hys as in cv::HOGDescriptor: L2, clip at l2_hys_clip, L2 again
};

/// How the gradient angle is computed.
enum class hog_angle {
    exact,        ///< std::atan2 in double
    opencv_fast,  ///< OpenCV's cv::fastAtan2 polynomial in float (about 0.01 degree error), as cartToPolar uses
};

/// The book's defaults (Sect. 4.2.2): 64x128 window, 8x8 cells, 2x2 cells per block, stride 8
/// (50% overlap), 9 unsigned bins. Sizes in pixels.
struct hog_parameters {
    extent<int> window{64, 128};
    extent<int> cell{8, 8};
    extent<int> block_cells{2, 2};
    extent<int> block_stride{8, 8};
    int bins = 9;
    bool signed_gradient = false;  ///< false: 0-180 degrees (the book's "unsigned case"); true: 0-360
    hog_block_norm norm = hog_block_norm::l2;
    double l2_epsilon = 0.0;    ///< l2: v / sqrt(|v|^2 + eps^2); 0 = the book's unit vector (an all-zero block stays zero)
    double l2_hys_clip = 0.2;   ///< l2_hys: clipping threshold (OpenCV L2HysThreshold)
    bool gamma_sqrt = false;    ///< use sqrt(intensity) (OpenCV gammaCorrection = true)
    double gaussian_sigma = 0;  ///< Gaussian weight of the pixels of a block around its centre; 0 = none
    bool spatial_interpolation = false;  ///< vote into the up to 4 nearest cells of the block (trilinear voting)
    hog_angle angle = hog_angle::exact;

    [[nodiscard]] constexpr extent<int> block() const noexcept {
        return {block_cells.width * cell.width, block_cells.height * cell.height};
    }
    [[nodiscard]] constexpr extent<int> blocks() const noexcept {
        return {(window.width - block().width) / block_stride.width + 1,
                (window.height - block().height) / block_stride.height + 1};
    }
    [[nodiscard]] constexpr std::size_t block_size() const noexcept {
        return static_cast<std::size_t>(block_cells.width) * static_cast<std::size_t>(block_cells.height) *
               static_cast<std::size_t>(bins);
    }
    /// Descriptor length: blocks x cells per block x bins (105 x 36 = 3,780 for the defaults).
    [[nodiscard]] constexpr std::size_t descriptor_size() const noexcept {
        return static_cast<std::size_t>(blocks().width) * static_cast<std::size_t>(blocks().height) * block_size();
    }

    /// The book's HOG: plain L2 block normalisation, each pixel votes into its own cell only.
    [[nodiscard]] static constexpr hog_parameters book(extent<int> window = {64, 128}) {
        hog_parameters p;
        p.window = window;
        return p;
    }
    /// cv::HOGDescriptor(window, Size(16,16), Size(8,8), Size(8,8), 9) with its defaults
    /// winSigma = -1 (-> (16+16)/8 = 4), L2Hys 0.2, gammaCorrection = `gamma_correction`.
    /// (The default-constructed cv::HOGDescriptor() has gammaCorrection = true; the constructor with
    /// sizes defaults to false.)
    [[nodiscard]] static constexpr hog_parameters opencv(extent<int> window = {64, 128}, bool gamma_correction = false) {
        hog_parameters p;
        p.window = window;
        p.norm = hog_block_norm::l2_hys;
        p.gamma_sqrt = gamma_correction;
        p.gaussian_sigma = (p.block().width + p.block().height) / 8.0;
        p.spatial_interpolation = true;
        p.angle = hog_angle::opencv_fast;
        return p;
    }
};

/// Eq. 4.10: the gradient vector at a pixel by central differences,
/// dx = I(x+1, y) - I(x-1, y), dy = I(x, y+1) - I(x, y-1).
/// The book prints absolute differences |94 - 56| = 38; we keep the sign, which gives the same
/// magnitude and, for positive differences, the same angle, and tells 45 from 135 degrees.
struct gradient_vector {
    double dx = 0;
    double dy = 0;
    /// Eq. 4.11: sqrt(dx^2 + dy^2).
    [[nodiscard]] double magnitude() const noexcept { return std::hypot(dx, dy); }
    /// Eq. 4.12: the direction in degrees, in [0, 360) (atan2(dy, dx); 0 for a zero vector).
    [[nodiscard]] double angle_degrees() const noexcept {
        double a = std::atan2(dy, dx) * (180.0 / std::numbers::pi);
        if (a < 0) a += 360.0;
        return a >= 360.0 ? a - 360.0 : a;
    }
};

namespace detail {
/// OpenCV's BORDER_REFLECT_101 for one step outside [0, n): -1 -> 1, n -> n-2 (n >= 2).
constexpr int hog_reflect101(int i, int n) noexcept { return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i); }

/// cv::fastAtan2's polynomial (degrees in [0, 360)), in float like OpenCV's atan_f32.
inline float opencv_fast_atan2_degrees(float y, float x) noexcept {
    constexpr float r2d = static_cast<float>(180.0 / std::numbers::pi);
    constexpr float p1 = 0.9997878412794807f * r2d, p3 = -0.3258083974640975f * r2d;
    constexpr float p5 = 0.1555786518463281f * r2d, p7 = -0.04432655554792128f * r2d;
    constexpr float eps = static_cast<float>(2.2204460492503131e-16);
    const float ax = std::abs(x), ay = std::abs(y);
    float a;
    if (ax >= ay) {
        const float c = ay / (ax + eps), c2 = c * c;
        a = (((p7 * c2 + p5) * c2 + p3) * c2 + p1) * c;
    } else {
        const float c = ax / (ay + eps), c2 = c * c;
        a = 90.f - (((p7 * c2 + p5) * c2 + p3) * c2 + p1) * c;
    }
    if (x < 0) a = 180.f - a;
    if (y < 0) a = 360.f - a;
    return a;
}
}  // namespace detail

/// Eq. 4.10 at (x, y) of `view`; neighbours outside the view are mirrored (reflect-101, like OpenCV).
/// Throws vigil::error when (x, y) is outside the view or the view is smaller than 2x2.
[[nodiscard]] inline gradient_vector central_gradient(image_view<const gray8> view, int x, int y) {
    if (view.width() < 2 || view.height() < 2)
        fail("central_gradient: view " + std::to_string(view.width()) + "x" + std::to_string(view.height()) +
             " is smaller than 2x2");
    if (!view.bounds().contains(point<int>{x, y}))
        fail("central_gradient: pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") outside the view");
    const int xm = detail::hog_reflect101(x - 1, view.width()), xp = detail::hog_reflect101(x + 1, view.width());
    const int ym = detail::hog_reflect101(y - 1, view.height()), yp = detail::hog_reflect101(y + 1, view.height());
    return {static_cast<double>(view(xp, y)) - view(xm, y), static_cast<double>(view(x, yp)) - view(x, ym)};
}

/// A gradient's vote split between the two bins whose defining directions (bin centres
/// 10, 30, ..., 170 degrees for 9 unsigned bins) enclose its angle, by linear interpolation
/// (Sect. 4.2.2: 25 degrees gives 75% to the 30-degree bin and 25% to the 10-degree bin).
struct orientation_vote {
    int bin[2]{};
    double weight[2]{};
};

/// Throws vigil::error for bins < 1 or a non-finite angle.
[[nodiscard]] inline orientation_vote hog_vote(double angle_degrees, int bins = 9, bool signed_gradient = false) {
    if (bins < 1) fail("hog_vote: bins = " + std::to_string(bins) + ", expected at least 1");
    if (!std::isfinite(angle_degrees)) fail("hog_vote: angle is not finite");
    const double range = signed_gradient ? 360.0 : 180.0;
    double a = std::fmod(angle_degrees, range);
    if (a < 0) a += range;
    const double pos = a * bins / range - 0.5;  // bin b is centred at (b + 0.5) * range / bins
    const double lower = std::floor(pos);
    const double frac = pos - lower;
    int b0 = static_cast<int>(lower) % bins;
    if (b0 < 0) b0 += bins;
    orientation_vote v;
    v.bin[0] = b0;
    v.bin[1] = (b0 + 1) % bins;
    v.weight[0] = 1.0 - frac;
    v.weight[1] = frac;
    return v;
}

namespace detail {
/// One pixel's orientation vote: magnitude * (1 - alpha) into bin[0], magnitude * alpha into bin[1].
struct hog_gradient_vote {  // 12 bytes: a 64x128 window's table stays below malloc's mmap threshold
    float vote[2];
    std::uint8_t bin[2];
};
}  // namespace detail

/// The scratch memory of hog::compute: the window's gradient votes and three rows. A per-frame
/// loop that keeps one (per thread) allocates nothing after its first call of a window size
/// ("No allocation per frame", DESIGN.md); the descriptors do not depend on what it held before.
/// Not shared between threads computing at the same time.
class hog_workspace {
public:
    hog_workspace() = default;
    /// Bytes reserved, for tests and budgets.
    [[nodiscard]] std::size_t capacity_bytes() const noexcept {
        return votes_.capacity() * sizeof(detail::hog_gradient_vote) + xmap_.capacity() * sizeof(int) +
               (dxs_.capacity() + dys_.capacity()) * sizeof(float);
    }

private:
    friend class hog;
    std::vector<detail::hog_gradient_vote> votes_;
    std::vector<int> xmap_;
    std::vector<float> dxs_, dys_;
};

/// A HOG descriptor computer: a value holding validated parameters and per-pixel voting tables.
/// compute() is const and thread-safe.
///
/// Descriptor layout (cv::HOGDescriptor's): blocks column by column (block (bx, by) at index
/// bx * blocks().height + by), inside a block the cells column by column (cell (cx, cy) at
/// cx * block_cells.height + cy), inside a cell the bins in order.
class hog {
public:
    explicit hog(const hog_parameters& p = hog_parameters::book()) : p_(p) {
        auto positive = [](extent<int> e) { return e.width > 0 && e.height > 0; };
        if (!positive(p.window) || !positive(p.cell) || !positive(p.block_cells) || !positive(p.block_stride))
            fail("hog: window, cell, block_cells and block_stride must all be positive");
        if (p.bins < 1 || p.bins > 255) fail("hog: bins = " + std::to_string(p.bins) + ", expected 1..255");
        const extent<int> b = p.block();
        if (b.width > p.window.width || b.height > p.window.height)
            fail("hog: block " + std::to_string(b.width) + "x" + std::to_string(b.height) + " larger than the window " +
                 std::to_string(p.window.width) + "x" + std::to_string(p.window.height));
        if ((p.window.width - b.width) % p.block_stride.width != 0 ||
            (p.window.height - b.height) % p.block_stride.height != 0)
            fail("hog: (window - block) is not a multiple of the block stride");
        if (!(p.gaussian_sigma >= 0) || !(p.l2_epsilon >= 0) || !(p.l2_hys_clip > 0))
            fail("hog: gaussian_sigma and l2_epsilon must be >= 0, l2_hys_clip > 0");

        // Per-pixel tables of a block, as in Dalal-Triggs / OpenCV: the Gaussian weight, and the
        // cells (at most 4) with their bilinear spatial weights max(0, 1 - |c - cell position|).
        const int nx = p.block_cells.width, ny = p.block_cells.height;
        const float scale = p.gaussian_sigma > 0 ? 1.f / (static_cast<float>(p.gaussian_sigma) *
                                                          static_cast<float>(p.gaussian_sigma) * 2.f)
                                                 : 0.f;
        const float half_w = static_cast<float>(b.width) * 0.5f, half_h = static_cast<float>(b.height) * 0.5f;
        for (int i = 0; i < b.height; ++i)
            for (int j = 0; j < b.width; ++j) {
                pixel_votes v;
                v.pixel = static_cast<std::ptrdiff_t>(i) * p.window.width + j;
                float weight = 1.f;
                if (p.gaussian_sigma > 0) {
                    const float di = static_cast<float>(i) - half_h, dj = static_cast<float>(j) - half_w;
                    weight = std::exp(-(di * di + dj * dj) * scale);
                }
                if (!p.spatial_interpolation) {
                    const int cx = j / p.cell.width, cy = i / p.cell.height;
                    v.offset[0] = (cx * ny + cy) * p.bins;
                    v.weight[0] = weight;
                    v.count = 1;
                    groups_[0].push_back(v);
                    continue;
                }
                const float fx = (static_cast<float>(j) + 0.5f) / static_cast<float>(p.cell.width) - 0.5f;
                const float fy = (static_cast<float>(i) + 0.5f) / static_cast<float>(p.cell.height) - 0.5f;
                const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
                const float ax = fx - static_cast<float>(x0), ay = fy - static_cast<float>(y0);
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        const int cx = x0 + dx, cy = y0 + dy;
                        if (cx < 0 || cx >= nx || cy < 0 || cy >= ny) continue;
                        const float wx = dx ? ax : 1.f - ax, wy = dy ? ay : 1.f - ay;
                        v.offset[v.count] = (cx * ny + cy) * p.bins;
                        v.weight[v.count] = weight * (wx * wy);
                        ++v.count;
                    }
                // 1 or 2 cells across times 1 or 2 cells down: a pixel reaches 1, 2 or 4 cells.
                if (v.count == 1) groups_[0].push_back(v);
                else if (v.count == 2) groups_[1].push_back(v);
                else groups_[2].push_back(v);
            }
    }

    [[nodiscard]] const hog_parameters& parameters() const noexcept { return p_; }
    [[nodiscard]] std::size_t descriptor_size() const noexcept { return p_.descriptor_size(); }

    /// The descriptor of the window whose top-left corner is `origin` in `image`. Gradients at the
    /// window's edge use the image's pixels beyond it; at the image's edge they mirror
    /// (reflect-101), as cv::HOGDescriptor::compute does with zero padding. `workspace` holds the
    /// scratch memory (reused: no allocation once it has served a window of this size).
    /// Throws vigil::error when the window is not inside the image or `out` has the wrong size.
    void compute(image_view<const gray8> image, point<int> origin, std::span<float> out, hog_workspace& workspace) const {
        require_inside(rect<int>{origin.x, origin.y, p_.window.width, p_.window.height}, image.bounds(), "hog::compute");
        if (image.width() < 2 || image.height() < 2) fail("hog::compute: image smaller than 2x2");
        if (out.size() != descriptor_size())
            fail("hog::compute: output has " + std::to_string(out.size()) + " values, the descriptor has " +
                 std::to_string(descriptor_size()));
        gradients(image, origin, workspace);
        const detail::hog_gradient_vote* grad = workspace.votes_.data();
        const extent<int> nb = p_.blocks();
        const std::size_t bs = p_.block_size();
        const int w = p_.window.width;
        for (int bx = 0; bx < nb.width; ++bx)
            for (int by = 0; by < nb.height; ++by) {
                float* hist = out.data() + static_cast<std::size_t>(bx * nb.height + by) * bs;
                std::fill(hist, hist + bs, 0.f);
                const int x0 = bx * p_.block_stride.width, y0 = by * p_.block_stride.height;
                const detail::hog_gradient_vote* base = grad + static_cast<std::ptrdiff_t>(y0) * w + x0;
                // Pixels grouped by the number of cells they vote into (1, 2 or 4), so the inner
                // loops have fixed trip counts.
                accumulate<1>(hist, base, groups_[0]);
                accumulate<2>(hist, base, groups_[1]);
                accumulate<4>(hist, base, groups_[2]);
                normalise(hist, bs);
            }
    }
    /// The same with a workspace of its own (allocated for this call).
    void compute(image_view<const gray8> image, point<int> origin, std::span<float> out) const {
        hog_workspace workspace;
        compute(image, origin, out, workspace);
    }
    /// The descriptor of a view of exactly the window size, into `out` (resized to
    /// descriptor_size(): once it has that size, no allocation), scratch memory in `workspace`.
    void compute(image_view<const gray8> window, std::vector<float>& out, hog_workspace& workspace) const {
        require_window_size(window);
        out.resize(descriptor_size());
        compute(window, point<int>{0, 0}, out, workspace);
    }
    /// The descriptor of a view of exactly the window size.
    [[nodiscard]] std::vector<float> compute(image_view<const gray8> window) const {
        require_window_size(window);
        std::vector<float> out(descriptor_size());
        compute(window, point<int>{0, 0}, out);
        return out;
    }

private:
    struct pixel_votes {
        int count = 0;
        int offset[4]{};
        float weight[4]{};
        std::ptrdiff_t pixel = 0;  // i * window width + j for block pixel (j, i)
    };
    void require_window_size(image_view<const gray8> window) const {
        if (window.width() != p_.window.width || window.height() != p_.window.height)
            fail("hog::compute: view " + std::to_string(window.width()) + "x" + std::to_string(window.height()) +
                 " differs from the window " + std::to_string(p_.window.width) + "x" +
                 std::to_string(p_.window.height) + " (resize it first)");
    }

    template <int count>
    static void accumulate(float* hist, const detail::hog_gradient_vote* base, const std::vector<pixel_votes>& group) noexcept {
        for (const pixel_votes& v : group) {
            const detail::hog_gradient_vote& g = base[v.pixel];
            for (int c = 0; c < count; ++c) {
                float* h = hist + v.offset[c];
                h[g.bin[0]] += g.vote[0] * v.weight[c];
                h[g.bin[1]] += g.vote[1] * v.weight[c];
            }
        }
    }

    /// The window's votes into workspace.votes_ (Eq. 4.10-4.12), row by row.
    void gradients(image_view<const gray8> image, point<int> origin, hog_workspace& workspace) const {
        const int w = p_.window.width, h = p_.window.height;
        std::vector<detail::hog_gradient_vote>& g = workspace.votes_;
        g.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));  // every entry written below
        float lut[256];
        for (int v = 0; v < 256; ++v) lut[v] = p_.gamma_sqrt ? std::sqrt(static_cast<float>(v)) : static_cast<float>(v);
        const int bins = p_.bins;
        const double range = p_.signed_gradient ? 2 * std::numbers::pi : std::numbers::pi;
        const float angle_scale = static_cast<float>(bins / range);
        constexpr float degrees_to_radians = static_cast<float>(std::numbers::pi / 180.0);
        std::vector<int>& xmap = workspace.xmap_;  // column of x - 1 .. x + w
        xmap.resize(static_cast<std::size_t>(w) + 2);
        for (int x = -1; x <= w; ++x)
            xmap[static_cast<std::size_t>(x + 1)] = detail::hog_reflect101(origin.x + x, image.width());
        std::vector<float>& dxs = workspace.dxs_;
        std::vector<float>& dys = workspace.dys_;
        dxs.resize(static_cast<std::size_t>(w));
        dys.resize(static_cast<std::size_t>(w));
        // The vote of one pixel from its bin position `pos` (bin centre at integer + 0.5) and magnitude.
        auto store = [&](detail::hog_gradient_vote& o, float pos, int bin, float mag) {
            const float alpha = pos - static_cast<float>(bin);
            // pos is in [-0.5, 2 bins): fold without a division (unsigned gradients fold 180-360).
            if (bin < 0) bin += bins;
            else if (bin >= bins) bin -= bins;
            if (bin >= bins) bin -= bins;
            o.vote[0] = mag * (1.f - alpha);
            o.vote[1] = mag * alpha;
            o.bin[0] = static_cast<std::uint8_t>(bin);
            o.bin[1] = static_cast<std::uint8_t>(bin + 1 < bins ? bin + 1 : 0);
        };
        for (int y = 0; y < h; ++y) {
            const int ay = origin.y + y;
            const gray8* row = image.row_ptr(ay);
            const gray8* up = image.row_ptr(detail::hog_reflect101(ay - 1, image.height()));
            const gray8* down = image.row_ptr(detail::hog_reflect101(ay + 1, image.height()));
            for (int x = 0; x < w; ++x) {  // Eq. 4.10
                const auto ux = static_cast<std::size_t>(x);
                dxs[ux] = lut[row[xmap[ux + 2]]] - lut[row[xmap[ux]]];
                dys[ux] = lut[down[origin.x + x]] - lut[up[origin.x + x]];
            }
            detail::hog_gradient_vote* out = g.data() + static_cast<std::ptrdiff_t>(y) * w;
            int x = 0;
#if defined(__SSE2__)
            if (p_.angle == hog_angle::opencv_fast) {
                // Four pixels at a time, the same float operations in the same order as the scalar
                // code below (IEEE single precision: identical results).
                const __m128 sign = _mm_set1_ps(-0.f), eps = _mm_set1_ps(static_cast<float>(2.2204460492503131e-16));
                constexpr float r2d = static_cast<float>(180.0 / std::numbers::pi);
                const __m128 p1 = _mm_set1_ps(0.9997878412794807f * r2d), p3 = _mm_set1_ps(-0.3258083974640975f * r2d);
                const __m128 p5 = _mm_set1_ps(0.1555786518463281f * r2d), p7 = _mm_set1_ps(-0.04432655554792128f * r2d);
                const __m128 zero = _mm_setzero_ps(), c90 = _mm_set1_ps(90.f), c180 = _mm_set1_ps(180.f),
                             c360 = _mm_set1_ps(360.f), d2r = _mm_set1_ps(degrees_to_radians),
                             scale = _mm_set1_ps(angle_scale), half = _mm_set1_ps(0.5f);
                alignas(16) float pos4[4], mag4[4];
                alignas(16) int bin4[4];
                for (; x + 4 <= w; x += 4) {
                    const __m128 dx = _mm_loadu_ps(&dxs[static_cast<std::size_t>(x)]);
                    const __m128 dy = _mm_loadu_ps(&dys[static_cast<std::size_t>(x)]);
                    const __m128 mag = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)));
                    const __m128 ax = _mm_andnot_ps(sign, dx), ay = _mm_andnot_ps(sign, dy);
                    const __m128 c = _mm_div_ps(_mm_min_ps(ax, ay), _mm_add_ps(_mm_max_ps(ax, ay), eps));
                    const __m128 c2 = _mm_mul_ps(c, c);
                    __m128 a = _mm_add_ps(_mm_mul_ps(p7, c2), p5);
                    a = _mm_add_ps(_mm_mul_ps(a, c2), p3);
                    a = _mm_mul_ps(_mm_add_ps(_mm_mul_ps(a, c2), p1), c);
                    __m128 m = _mm_cmplt_ps(ax, ay);
                    a = _mm_or_ps(_mm_and_ps(m, _mm_sub_ps(c90, a)), _mm_andnot_ps(m, a));
                    m = _mm_cmplt_ps(dx, zero);
                    a = _mm_or_ps(_mm_and_ps(m, _mm_sub_ps(c180, a)), _mm_andnot_ps(m, a));
                    m = _mm_cmplt_ps(dy, zero);
                    a = _mm_or_ps(_mm_and_ps(m, _mm_sub_ps(c360, a)), _mm_andnot_ps(m, a));
                    const __m128 pos = _mm_sub_ps(_mm_mul_ps(_mm_mul_ps(a, d2r), scale), half);
                    __m128i bin = _mm_cvttps_epi32(pos);  // truncation, then down by one where it rounded up
                    bin = _mm_add_epi32(bin, _mm_castps_si128(_mm_cmplt_ps(pos, _mm_cvtepi32_ps(bin))));
                    _mm_store_ps(pos4, pos);
                    _mm_store_ps(mag4, mag);
                    _mm_store_si128(reinterpret_cast<__m128i*>(bin4), bin);
                    for (int k = 0; k < 4; ++k) store(out[x + k], pos4[k], bin4[k], mag4[k]);
                }
            }
#endif
            for (; x < w; ++x) {
                const float dx = dxs[static_cast<std::size_t>(x)], dy = dys[static_cast<std::size_t>(x)];
                const float mag = std::sqrt(dx * dx + dy * dy);  // Eq. 4.11
                float pos;                                       // Eq. 4.12, in bins
                if (p_.angle == hog_angle::opencv_fast) {
                    const float radians = detail::opencv_fast_atan2_degrees(dy, dx) * degrees_to_radians;
                    pos = radians * angle_scale - 0.5f;
                } else {
                    double radians = std::atan2(dy, dx);  // std::atan2(float, float)
                    if (radians < 0) radians += 2 * std::numbers::pi;
                    pos = static_cast<float>(radians * (bins / range) - 0.5);
                }
                store(out[x], pos, static_cast<int>(std::floor(pos)), mag);
            }
        }
    }

    void normalise(float* hist, std::size_t n) const {
        if (p_.norm == hog_block_norm::l2) {
            double sum = 0;
            for (std::size_t i = 0; i < n; ++i) sum += static_cast<double>(hist[i]) * hist[i];
            const double len = std::sqrt(sum + p_.l2_epsilon * p_.l2_epsilon);
            const float scale = len > 0 ? static_cast<float>(1.0 / len) : 0.f;
            for (std::size_t i = 0; i < n; ++i) hist[i] *= scale;
            return;
        }
        // L2-Hys exactly as cv::HOGDescriptor: 1 / (|v| + 0.1 n), clip, 1 / (|v| + 1e-3).
        float sum = 0;
        for (std::size_t i = 0; i < n; ++i) sum += hist[i] * hist[i];
        float scale = 1.f / (std::sqrt(sum) + static_cast<float>(n) * 0.1f);
        const float clip = static_cast<float>(p_.l2_hys_clip);
        sum = 0;
        for (std::size_t i = 0; i < n; ++i) {
            hist[i] = std::min(hist[i] * scale, clip);
            sum += hist[i] * hist[i];
        }
        scale = 1.f / (std::sqrt(sum) + 1e-3f);
        for (std::size_t i = 0; i < n; ++i) hist[i] *= scale;
    }

    hog_parameters p_;
    std::vector<pixel_votes> groups_[3];  // pixels voting into 1, 2 and 4 cells
};

}  // namespace vigil::inline VIGIL_ABI
