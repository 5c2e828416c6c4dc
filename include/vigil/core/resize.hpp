// Bilinear resizing of 8-bit grey images, bit-exact with OpenCV 4.6's cv::resize:
//   resize_linear       = cv::resize(src, dst, dst.size(), 0, 0, INTER_LINEAR)
//   resize_linear_exact = cv::resize(src, dst, dst.size(), 0, 0, INTER_LINEAR_EXACT), the resize
//                         cv::CascadeClassifier uses to build its image pyramid.
// Both map destination pixel centres to source coordinates, sx = (dx + 0.5) * W/w - 0.5, and clamp
// at the borders (replicate). They differ only in their fixed-point arithmetic, which is written
// out below step by step; an exact 2:1 reduction in both directions is, as in OpenCV, the 2x2 box
// average (INTER_AREA's fast path) in both.
//
// Speed: like OpenCV, each source row is interpolated horizontally once into a fixed-point row
// buffer (two buffers, swapped as the destination walks down), and every destination row is one
// vertical blend of two buffers. The per-column offsets and weights are computed once per call.
// Both passes run as SSE2 (the x86-64 baseline) or AVX2 kernels (detail/resize_simd.hpp); the
// portable loops below are the reference, and the tests compare every kernel with cv::resize.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vigil/core/config.hpp"
#include "vigil/core/detail/resize_simd.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/image_view.hpp"
#include "vigil/core/pixel.hpp"

namespace vigil::inline VIGIL_ABI {

namespace detail {

/// Round to nearest, ties to even (cvRound on x86-64, lrint in the default rounding mode).
inline int round_half_even(double v) { return static_cast<int>(std::nearbyint(v)); }
inline int round_half_even(float v) { return static_cast<int>(std::nearbyint(v)); }

/// The 2:1 box reduction, (a + b + c + d + 2) >> 2, that OpenCV substitutes for both bilinear
/// modes when the destination is exactly half the source in both directions.
inline void resize_half(image_view<const gray8> src, image_view<gray8> dst) {
    for (int y = 0; y < dst.height(); ++y) {
        const gray8* s0 = src.row_ptr(2 * y);
        const gray8* s1 = src.row_ptr(2 * y + 1);
        gray8* d = dst.row_ptr(y);
        for (int x = 0; x < dst.width(); ++x)
            d[x] = static_cast<gray8>((s0[2 * x] + s0[2 * x + 1] + s1[2 * x] + s1[2 * x + 1] + 2) >> 2);
    }
}

/// True when OpenCV takes the box path: 1 / (dst/src) equals 2 to within DBL_EPSILON both ways.
inline bool is_exact_half(int src_w, int src_h, int dst_w, int dst_h) {
    const double sx = 1.0 / (static_cast<double>(dst_w) / src_w);
    const double sy = 1.0 / (static_cast<double>(dst_h) / src_h);
    const double eps = 2.220446049250313e-16;
    return std::abs(sx - 2.0) < eps && std::abs(sy - 2.0) < eps;
}

inline bool prepare_resize(image_view<const gray8> src, image_view<gray8> dst, const char* what) {
    require_non_empty(src, what);
    require_non_empty(dst, what);
    if (src.width() == dst.width() && src.height() == dst.height()) {
        copy(src, dst);
        return false;
    }
    if (is_exact_half(src.width(), src.height(), dst.width(), dst.height())) {
        resize_half(src, dst);
        return false;
    }
    return true;
}

/// INTER_LINEAR's per-column table: source offset and the weights (1 - fx, fx) in 11-bit fixed
/// point, computed in float as OpenCV does: fx = float((dx + 0.5) * scale - 0.5), alpha =
/// round(2048 * (1 - fx)), round(2048 * fx). Columns from `xmax` on lie right of the last source
/// centre and take the last pixel, times 2048.
struct linear_columns {
    std::vector<int> offset;
    std::vector<std::int16_t> alpha;  // interleaved (a0, a1) per column
    int xmax = 0;
};

inline linear_columns make_linear_columns(int sw, int dw) {
    constexpr int coef_scale = 2048;  // INTER_RESIZE_COEF_SCALE
    const double scale_x = 1.0 / (static_cast<double>(dw) / sw);
    linear_columns c;
    c.offset.assign(static_cast<std::size_t>(dw), 0);
    c.alpha.assign(static_cast<std::size_t>(dw) * 2, 0);
    c.xmax = dw;
    for (int dx = 0; dx < dw; ++dx) {
        float fx = static_cast<float>((dx + 0.5) * scale_x - 0.5);
        int sx = static_cast<int>(std::floor(fx));
        fx -= static_cast<float>(sx);
        if (sx < 0) fx = 0.f, sx = 0;
        if (sx + 1 >= sw) {
            c.xmax = std::min(c.xmax, dx);
            if (sx >= sw - 1) fx = 0.f, sx = sw - 1;
        }
        c.offset[static_cast<std::size_t>(dx)] = sx;
        c.alpha[static_cast<std::size_t>(2 * dx)] =
            static_cast<std::int16_t>(round_half_even((1.f - fx) * static_cast<float>(coef_scale)));
        c.alpha[static_cast<std::size_t>(2 * dx + 1)] =
            static_cast<std::int16_t>(round_half_even(fx * static_cast<float>(coef_scale)));
    }
    return c;
}

/// INTER_LINEAR's coefficients for destination row dy: the two source rows (clamped to the image)
/// and their 11-bit weights b0, b1, from the unclamped fy.
struct linear_row {
    int r0, r1, b0, b1;
};

inline linear_row make_linear_row(int dy, double scale_y, int sh) {
    constexpr int coef_scale = 2048;
    float fy = static_cast<float>((dy + 0.5) * scale_y - 0.5);
    const int sy = static_cast<int>(std::floor(fy));
    fy -= static_cast<float>(sy);
    return {std::clamp(sy, 0, sh - 1), std::clamp(sy + 1, 0, sh - 1),
            round_half_even((1.f - fy) * static_cast<float>(coef_scale)),
            round_half_even(fy * static_cast<float>(coef_scale))};
}

/// The two horizontally interpolated source rows that destination rows blend, in two buffers.
/// Walking down, a source row is interpolated once: the row still needed moves from the second
/// buffer to the first instead of being interpolated again. `fill(r, out)` interpolates row r.
template <class T>
struct source_rows {
    T* row[2];
    int held[2] = {-1, -1};

    template <class Fill>
    void hold_first(int r, Fill& fill) {
        if (held[0] == r) return;
        if (held[1] == r) {
            std::swap(row[0], row[1]);
            std::swap(held[0], held[1]);
        } else {
            fill(r, row[0]);
            held[0] = r;
        }
    }
    template <class Fill>
    void hold(int r0, int r1, Fill& fill) {
        hold_first(r0, fill);
        if (held[1] != r1) {
            fill(r1, row[1]);
            held[1] = r1;
        }
    }
};

/// INTER_LINEAR's walk down the destination, for either kernel set: row dy blends source rows
/// r0, r1 with weights b0, b1 (make_linear_row); `blend(h0, h1, b0, b1, dy)` writes it.
template <class T, class Fill, class Blend>
void linear_rows(int sh, int dh, source_rows<T> rows, Fill fill, Blend blend) {
    const double scale_y = 1.0 / (static_cast<double>(dh) / sh);
    for (int dy = 0; dy < dh; ++dy) {
        const linear_row r = make_linear_row(dy, scale_y, sh);
        rows.hold(r.r0, r.r1, fill);
        blend(rows.row[0], rows.row[1], r.b0, r.b1, dy);
    }
}

/// INTER_LINEAR, portable loops (the reference for the vector kernels).
inline void resize_linear_portable(image_view<const gray8> src, image_view<gray8> dst) {
    constexpr int coef_scale = 2048;
    const int dw = dst.width();
    const linear_columns c = make_linear_columns(src.width(), dw);
    std::vector<int> buffer(static_cast<std::size_t>(dw) * 2);
    const auto horizontal = [&](int sy, int* out) {
        const gray8* s = src.row_ptr(sy);
        int dx = 0;
        for (; dx < c.xmax; ++dx) {
            const int sx = c.offset[static_cast<std::size_t>(dx)];
            out[dx] = s[sx] * c.alpha[static_cast<std::size_t>(2 * dx)] + s[sx + 1] * c.alpha[static_cast<std::size_t>(2 * dx + 1)];
        }
        for (; dx < dw; ++dx) out[dx] = s[c.offset[static_cast<std::size_t>(dx)]] * coef_scale;
    };
    const auto blend = [&](const int* s0, const int* s1, int b0, int b1, int dy) {
        gray8* d = dst.row_ptr(dy);
        for (int x = 0; x < dw; ++x)
            d[x] = static_cast<gray8>((((b0 * (s0[x] >> 4)) >> 16) + ((b1 * (s1[x] >> 4)) >> 16) + 2) >> 2);
    };
    linear_rows(src.height(), dst.height(), source_rows<int>{{buffer.data(), buffer.data() + dw}}, horizontal, blend);
}

/// INTER_LINEAR_EXACT's per-axis table (columns or rows): offset of the first source sample and
/// the 8-bit weights; destinations before `first` copy sample 0, from `last` on sample n - 1.
struct exact_axis {
    std::vector<int> offset;
    std::vector<std::uint16_t> w0, w1;
    int first = 0, last = 0;
};

/// Fills `a` (its vectors reused) with the table for `source` -> `target` samples.
inline void fill_exact_axis(int source, int target, exact_axis& a) {
    a.first = 0;
    a.offset.assign(static_cast<std::size_t>(target), 0);
    a.w0.assign(static_cast<std::size_t>(target), 0);
    a.w1.assign(static_cast<std::size_t>(target), 0);
    a.last = target;
    const double scale = 1.0 / (static_cast<double>(target) / source);
    for (int d = 0; d < target; ++d) {
        // Two roundings, as softdouble does (unfused: no FMA may merge them, see detail/simd.hpp).
        const double product = unfused(scale * (static_cast<double>(d) + 0.5));
        const double position = product - 0.5;
        const int cell = static_cast<int>(std::floor(position));
        if (cell >= 0 && source > 1) {
            if (cell < source - 1) {
                const auto w1 = static_cast<std::uint16_t>(round_half_even((position - static_cast<double>(cell)) * 256.0));
                a.offset[static_cast<std::size_t>(d)] = cell;
                a.w1[static_cast<std::size_t>(d)] = w1;
                a.w0[static_cast<std::size_t>(d)] = static_cast<std::uint16_t>(w1 >= 256 ? 0 : 256 - w1);
            } else {
                a.offset[static_cast<std::size_t>(d)] = source - 1;
                a.last = std::min(a.last, d);
            }
        } else {
            a.first = std::max(a.first, d + 1);
        }
    }
}

inline exact_axis make_exact_axis(int source, int target) {
    exact_axis a;
    fill_exact_axis(source, target, a);
    return a;
}

/// INTER_LINEAR_EXACT's walk down the destination, for either kernel set: rows above the first
/// source centre copy row 0 (`copy(h, dy)`), rows from `last` on copy row sh - 1, the rest blend
/// rows offset, offset + 1 (`blend(h0, h1, w0, w1, dy)`).
template <class Fill, class Blend, class Copy>
void exact_rows(const exact_axis& ay, int sh, int dh, source_rows<std::uint16_t> rows, Fill fill, Blend blend,
                Copy copy) {
    int dy = 0;
    for (; dy < std::min(ay.first, dh); ++dy) {
        rows.hold_first(0, fill);
        copy(rows.row[0], dy);
    }
    for (; dy < ay.last; ++dy) {
        const std::size_t i = static_cast<std::size_t>(dy);
        rows.hold(ay.offset[i], ay.offset[i] + 1, fill);
        blend(rows.row[0], rows.row[1], ay.w0[i], ay.w1[i], dy);
    }
    for (; dy < dh; ++dy) {
        rows.hold_first(sh - 1, fill);
        copy(rows.row[0], dy);
    }
}

/// The tables and row buffers of resize_linear_exact, kept by a caller that resizes frame after
/// frame (the cascade detector's pyramid) so that a resize allocates nothing once they have grown
/// to the largest size; their contents never carry over into a result.
struct resize_exact_scratch {
    exact_axis ax, ay;
    std::vector<std::uint16_t> buffer;
#if VIGIL_SIMD_X86
    resize_columns columns;
    std::vector<std::uint16_t> w0, w1;
#endif
};

/// INTER_LINEAR_EXACT, portable loops (the reference for the vector kernels).
inline void resize_linear_exact_portable(image_view<const gray8> src, image_view<gray8> dst, resize_exact_scratch& scratch) {
    const int sw = src.width(), sh = src.height(), dw = dst.width(), dh = dst.height();
    exact_axis& ax = scratch.ax;
    exact_axis& ay = scratch.ay;
    fill_exact_axis(sw, dw, ax);
    fill_exact_axis(sh, dh, ay);
    const auto horizontal = [&](int sy, std::uint16_t* out) {
        const gray8* s = src.row_ptr(sy);
        int dx = 0;
        for (; dx < ax.first; ++dx) out[dx] = static_cast<std::uint16_t>(s[0] << 8);
        for (; dx < ax.last; ++dx) {
            const std::size_t i = static_cast<std::size_t>(dx);
            const int sx = ax.offset[i];
            out[dx] = static_cast<std::uint16_t>(ax.w0[i] * s[sx] + ax.w1[i] * s[sx + 1]);
        }
        const int tail = s[ax.offset[static_cast<std::size_t>(dw - 1)]];
        for (; dx < dw; ++dx) out[dx] = static_cast<std::uint16_t>(tail << 8);
    };
    std::vector<std::uint16_t>& buffer = scratch.buffer;
    buffer.assign(static_cast<std::size_t>(dw) * 2, 0);
    const auto copy_row = [&](const std::uint16_t* h, int dy) {
        gray8* d = dst.row_ptr(dy);
        for (int x = 0; x < dw; ++x) d[x] = static_cast<gray8>((h[x] + 128) >> 8);
    };
    const auto blend = [&](const std::uint16_t* h0, const std::uint16_t* h1, std::uint32_t w0, std::uint32_t w1, int dy) {
        gray8* d = dst.row_ptr(dy);
        for (int x = 0; x < dw; ++x) d[x] = static_cast<gray8>((h0[x] * w0 + h1[x] * w1 + 32768u) >> 16);
    };
    exact_rows(ay, sh, dh, {{buffer.data(), buffer.data() + dw}}, horizontal, blend, copy_row);
}

#if VIGIL_SIMD_X86

/// The row kernels of one instruction set (see detail/resize_simd.hpp for what each computes).
struct resize_kernels {
    void (*linear_h)(const gray8*, const resize_columns&, const std::int16_t*, std::int16_t*, int);
    void (*linear_v)(const std::int16_t*, const std::int16_t*, int, int, gray8*, int);
    void (*exact_h)(const gray8*, const resize_columns&, const std::uint16_t*, const std::uint16_t*, std::uint16_t*, int);
    void (*exact_v)(const std::uint16_t*, const std::uint16_t*, int, int, gray8*, int);
    void (*exact_copy)(const std::uint16_t*, gray8*, int);
};

inline const resize_kernels& resize_kernels_sse2() {
    static constexpr resize_kernels k{linear_hrow_sse2, linear_vrow_sse2, exact_hrow_sse2, exact_vrow_sse2,
                                      exact_copy_row_sse2};
    return k;
}

inline const resize_kernels& resize_kernels_avx2() {
    static constexpr resize_kernels k{linear_hrow_avx2, linear_vrow_avx2, exact_hrow_avx2, exact_vrow_avx2,
                                      exact_copy_row_avx2};
    return k;
}

/// INTER_LINEAR with vector kernels; needs sw >= 2. The right border is folded into the pair
/// form, s[sw - 1] * 2048 = s[sw - 2] * 0 + s[sw - 1] * 2048, so one kernel covers the row; the
/// buffers hold the horizontal sums already shifted right by 4 (the vertical pass's first step).
inline void resize_linear_vector(image_view<const gray8> src, image_view<gray8> dst, const resize_kernels& k) {
    const int sw = src.width(), dw = dst.width();
    const int padded = resize_padded(dw);
    const linear_columns c = make_linear_columns(sw, dw);
    resize_columns columns;
    std::vector<int>& offset = columns.offset;
    offset.assign(static_cast<std::size_t>(padded), 0);                       // padding: pair (0, 1),
    std::vector<std::int16_t> alpha(static_cast<std::size_t>(padded) * 2, 0);  // weights 0
    for (int dx = 0; dx < dw; ++dx) {
        const std::size_t i = static_cast<std::size_t>(dx);
        if (dx < c.xmax) {
            offset[i] = c.offset[i];
            alpha[2 * i] = c.alpha[2 * i];
            alpha[2 * i + 1] = c.alpha[2 * i + 1];
        } else {
            offset[i] = sw - 2;
            alpha[2 * i + 1] = 2048;
        }
    }
    columns.plan(sw);
    const int stride = padded + resize_block;  // slack for the 32-entry AVX2 vertical steps
    std::vector<std::int16_t> buffer(static_cast<std::size_t>(stride) * 2);
    const auto fill = [&](int sy, std::int16_t* out) { k.linear_h(src.row_ptr(sy), columns, alpha.data(), out, padded); };
    const auto blend = [&](const std::int16_t* h0, const std::int16_t* h1, int b0, int b1, int dy) {
        k.linear_v(h0, h1, b0, b1, dst.row_ptr(dy), dw);
    };
    linear_rows(src.height(), dst.height(), source_rows<std::int16_t>{{buffer.data(), buffer.data() + stride}}, fill, blend);
}

/// INTER_LINEAR_EXACT with vector kernels; needs sw >= 2. Both borders are folded into the pair
/// form: s[0] << 8 = s[0] * 256 + s[1] * 0 and s[sw - 1] << 8 = s[sw - 2] * 0 + s[sw - 1] * 256.
inline void resize_linear_exact_vector(image_view<const gray8> src, image_view<gray8> dst, const resize_kernels& k,
                                       resize_exact_scratch& scratch) {
    const int sw = src.width(), sh = src.height(), dw = dst.width(), dh = dst.height();
    const int padded = resize_padded(dw);
    exact_axis& ax = scratch.ax;
    exact_axis& ay = scratch.ay;
    fill_exact_axis(sw, dw, ax);
    fill_exact_axis(sh, dh, ay);
    resize_columns& columns = scratch.columns;
    std::vector<int>& offset = columns.offset;
    offset.assign(static_cast<std::size_t>(padded), 0);
    std::vector<std::uint16_t>& w0 = scratch.w0;
    std::vector<std::uint16_t>& w1 = scratch.w1;
    w0.assign(static_cast<std::size_t>(padded), 0);
    w1.assign(static_cast<std::size_t>(padded), 0);
    for (int dx = 0; dx < dw; ++dx) {
        const std::size_t i = static_cast<std::size_t>(dx);
        if (dx < ax.first) {
            w0[i] = 256;
        } else if (dx < ax.last) {
            offset[i] = ax.offset[i];
            w0[i] = ax.w0[i];
            w1[i] = ax.w1[i];
        } else {
            offset[i] = sw - 2;
            w1[i] = 256;
        }
    }
    columns.plan(sw);
    const int stride = padded + resize_block;  // slack for the 32-entry AVX2 vertical steps
    std::vector<std::uint16_t>& buffer = scratch.buffer;
    buffer.assign(static_cast<std::size_t>(stride) * 2, 0);
    const auto fill = [&](int sy, std::uint16_t* out) {
        k.exact_h(src.row_ptr(sy), columns, w0.data(), w1.data(), out, padded);
    };
    const auto blend = [&](const std::uint16_t* h0, const std::uint16_t* h1, int a, int b, int dy) {
        k.exact_v(h0, h1, a, b, dst.row_ptr(dy), dw);
    };
    const auto copy = [&](const std::uint16_t* h, int dy) { k.exact_copy(h, dst.row_ptr(dy), dw); };
    exact_rows(ay, sh, dh, {{buffer.data(), buffer.data() + stride}}, fill, blend, copy);
}

/// The kernel set for `kernel`, or nullptr for the portable loops; throws when a kernel is
/// requested explicitly that this build or CPU lacks.
inline const resize_kernels* pick_resize_kernels(resize_kernel kernel) {
    switch (kernel) {
        case resize_kernel::portable: return nullptr;
        case resize_kernel::sse2: return &resize_kernels_sse2();
        case resize_kernel::avx2:
            (void)use_avx2(simd_path::avx2);  // throws when it is missing
            return &resize_kernels_avx2();
        case resize_kernel::automatic: break;
    }
    return cpu_has_avx2() ? &resize_kernels_avx2() : &resize_kernels_sse2();
}

#else

inline const void* pick_resize_kernels(resize_kernel kernel) {
    if (kernel == resize_kernel::sse2 || kernel == resize_kernel::avx2)
        fail("resize: a vector kernel was requested but none is compiled in (VIGIL_NO_SIMD or not x86-64)");
    return nullptr;
}

#endif  // VIGIL_SIMD_X86

/// resize_linear with a chosen kernel set (tests run each; `automatic` is what resize_linear uses).
inline void resize_linear(image_view<const gray8> src, image_view<gray8> dst, resize_kernel kernel) {
    const auto* k = pick_resize_kernels(kernel);
    if (!prepare_resize(src, dst, "resize_linear")) return;
#if VIGIL_SIMD_X86
    if (k && src.width() >= 2) return resize_linear_vector(src, dst, *k);
#endif
    (void)k;
    resize_linear_portable(src, dst);
}

/// resize_linear_exact with a chosen kernel set and the caller's scratch memory.
inline void resize_linear_exact(image_view<const gray8> src, image_view<gray8> dst, resize_kernel kernel,
                                resize_exact_scratch& scratch) {
    const auto* k = pick_resize_kernels(kernel);
    if (!prepare_resize(src, dst, "resize_linear_exact")) return;
#if VIGIL_SIMD_X86
    if (k && src.width() >= 2) return resize_linear_exact_vector(src, dst, *k, scratch);
#endif
    (void)k;
    resize_linear_exact_portable(src, dst, scratch);
}

/// resize_linear_exact with a chosen kernel set.
inline void resize_linear_exact(image_view<const gray8> src, image_view<gray8> dst, resize_kernel kernel) {
    resize_exact_scratch scratch;
    resize_linear_exact(src, dst, kernel, scratch);
}

}  // namespace detail

/// cv::resize INTER_LINEAR for 8-bit grey, bit for bit. Weights are 11-bit fixed point computed in
/// float (fx = float((dx + 0.5) * scale - 0.5), alpha = round(2048 * (1 - fx)), round(2048 * fx));
/// rows are interpolated horizontally into 32-bit sums, then vertically as
/// ((b0 * (S0 >> 4)) >> 16) + ((b1 * (S1 >> 4)) >> 16) + 2) >> 2, OpenCV's SIMD-consistent
/// formula. Throws vigil::error for empty views.
inline void resize_linear(image_view<const gray8> src, image_view<gray8> dst) {
    detail::resize_linear(src, dst, detail::resize_kernel::automatic);
}

/// cv::resize INTER_LINEAR_EXACT for 8-bit grey, bit for bit: 8-bit fixed-point weights from
/// correctly rounded double arithmetic, x = (1 / (dst/src)) * (d + 0.5) - 0.5, w1 = round_even(256 *
/// (x - floor x)), w0 = 256 - w1; a horizontal pass into 16-bit values (pixels left of the first
/// centre copy the first pixel, right of the last centre the last), then a vertical pass
/// (v0 * w0 + v1 * w1 + 2^15) >> 16. Throws vigil::error for empty views.
inline void resize_linear_exact(image_view<const gray8> src, image_view<gray8> dst) {
    detail::resize_linear_exact(src, dst, detail::resize_kernel::automatic);
}

}  // namespace vigil::inline VIGIL_ABI
