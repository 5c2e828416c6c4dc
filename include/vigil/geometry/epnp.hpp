// Perspective-n-point pose by EPnP (Lepetit, Moreno-Noguer, Fua, "EPnP: An accurate O(n) solution
// to the PnP problem", IJCV 81, 2009; the book's ref. [131]), the 2D-to-3D step of the head-pose
// estimation of Sect. 6.3.2 (the book's "EP5P": five face points, Eq. 6.20-6.22).
//
// Given n >= 4 object points Pw (in the object's own frame, e.g. a generic 3D face model), their
// pixels p in the image and the intrinsics K (Sect. 3.5), find R, t with K (R Pw + t) ~ p:
//   1. control points (Eq. 6.20): the centroid cw0 of the points and cw_i = cw0 + sqrt(lambda_i / n) u_i
//      along the principal axes u_i (PCA of the points); every point is Pw = sum_j alpha_j cw_j with
//      barycentric coordinates sum_j alpha_j = 1 (Eq. 6.20; the same alphas hold in the camera frame).
//   2. each point gives two rows of the 2n x 12 system M x = 0 in the unknown camera-frame control
//      points x = (cc0, cc1, cc2, cc3) (the projection with scalar projective parameters w_n of
//      Eq. 6.21-6.22): for pixel (u, v) and K = [fx s cx; 0 fy cy; 0 0 1]
//          sum_j alpha_j (fx X_j + s Y_j + (cx - u) Z_j) = 0,   sum_j alpha_j (fy Y_j + (cy - v) Z_j) = 0.
//   3. x lies near the null space of M^T M (12 x 12, accumulated in O(n) without forming M): x =
//      sum_{a<N} beta_a v_a with the eigenvectors v_a of its N smallest eigenvalues, N = 1..4.
//   4. the betas follow from the six distances |cc_i - cc_j| = |cw_i - cw_j|: closed form for N = 1,
//      linearisation for N = 2, 3, OpenCV's approximation for N = 4, each refined by Gauss-Newton
//      over all four betas (paper Sect. 3.4-3.5; OpenCV's calib3d/src/epnp.cpp does the same).
//   5. R, t by absolute orientation (Horn / Umeyama, SVD with the reflection fix) between the
//      object points and their camera-frame reconstructions; the N with the smallest mean
//      reprojection error wins.
// Planar point sets (all points in one plane, e.g. four points around the nose, Sect. 6.3.2) use
// three control points (the paper's planar case): a 2n x 9 system, three distances, N = 1..3.
//
// Degenerate input never gives undefined behaviour: solve_epnp throws vigil::error, try_solve_epnp
// returns nothing and says why (pnp_failure). See docs/pnp.md for the table of cases.
//
// Needs nothing beyond the standard library: the eigen-decomposition, QR and SVD are vigil's own
// (geometry/detail/decompositions.hpp, which says why), so the header compiles in about a second.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "vigil/core/config.hpp"
#include "vigil/core/error.hpp"
#include "vigil/core/geometry.hpp"
#include "vigil/geometry/camera.hpp"
#include "vigil/geometry/matrix.hpp"
#if VIGIL_DEFINE_ENGINES
#include "vigil/geometry/detail/decompositions.hpp"
#endif

namespace vigil::inline VIGIL_ABI {

/// Why a PnP problem could not be solved (try_solve_epnp); solve_epnp throws vigil::error instead.
enum class pnp_failure {
    none,                     ///< solved
    invalid_options,          ///< a threshold is negative or not finite, or gauss_newton_iterations < 0
    size_mismatch,            ///< object and image point arrays differ in length
    too_few_points,           ///< fewer than 4 correspondences (EPnP needs >= 4)
    not_finite,               ///< a NaN or infinite coordinate
    singular_intrinsics,      ///< fx or fy is 0 or an element of K is not finite
    coincident_points,        ///< all object points are the same point
    collinear_points,         ///< the object points lie on one line (rotation about it is unobservable)
    too_few_distinct_points,  ///< a planar set with fewer than 4 distinct points (repeated points)
    collinear_image_points,   ///< the image points lie on one line (the camera sees the plane edge-on)
    behind_camera,            ///< every solution puts some object point behind the camera (Zs <= 0)
    poor_fit,                 ///< the best pose's mean reprojection error exceeds max_reprojection_error
    no_solution               ///< the numerical solution broke down (not finite)
};

[[nodiscard]] constexpr std::string_view to_string(pnp_failure f) noexcept {
    switch (f) {
        case pnp_failure::none: return "none";
        case pnp_failure::invalid_options: return "invalid_options";
        case pnp_failure::size_mismatch: return "size_mismatch";
        case pnp_failure::too_few_points: return "too_few_points";
        case pnp_failure::not_finite: return "not_finite";
        case pnp_failure::singular_intrinsics: return "singular_intrinsics";
        case pnp_failure::coincident_points: return "coincident_points";
        case pnp_failure::collinear_points: return "collinear_points";
        case pnp_failure::too_few_distinct_points: return "too_few_distinct_points";
        case pnp_failure::collinear_image_points: return "collinear_image_points";
        case pnp_failure::behind_camera: return "behind_camera";
        case pnp_failure::poor_fit: return "poor_fit";
        case pnp_failure::no_solution: return "no_solution";
    }
    return "unknown";
}

/// The smallest number of correspondences EPnP accepts.
inline constexpr std::size_t epnp_min_points = 4;

struct epnp_options {
    /// Thickness / extent (sqrt of the smallest over the largest principal variance of the object
    /// points) below which the set counts as planar and the three-control-point variant runs.
    /// Out-of-plane offsets below this fraction of the extent are then ignored by the solver (the
    /// reprojection error is still computed with the true points).
    double planar_threshold = 1e-6;
    /// Width / extent (sqrt of the middle over the largest principal variance) below which the
    /// object points count as collinear: pnp_failure::collinear_points.
    double collinear_threshold = 1e-6;
    /// The same ratio for the image points (in pixels): below it, pnp_failure::collinear_image_points.
    double image_collinear_threshold = 1e-6;
    /// Gauss-Newton steps at most for the betas of each N (OpenCV runs 5 always; we stop earlier
    /// when a step no longer changes the betas or lowers the residual by less than 1e-9 of it, and
    /// keep the best iterate).
    int gauss_newton_iterations = 10;
    /// Mean reprojection error (pixels) above which the pose is refused (pnp_failure::poor_fit).
    /// Off by default. Correspondences that only fit a mirrored object (e.g. every point behind the
    /// camera) or wrong matches give a pose whose error is far above the pixel noise; set this to a
    /// few times the expected noise to have them fail instead.
    double max_reprojection_error = std::numeric_limits<double>::infinity();
};

/// The pose found: Ps = rotation * Pw + translation maps object points into the camera frame
/// (vigil::extrinsics, OpenCV's R and tvec).
struct pnp_result {
    mat3 rotation = mat3::identity();
    vec3 translation{};
    double reprojection_error = 0;      ///< mean pixel distance |K (R Pw + t) - p| over the points
    double rms_reprojection_error = 0;  ///< sqrt of the mean squared pixel distance
    int beta_count = 0;                 ///< N, the null-space dimension of the chosen solution (1..4)
    bool planar = false;                ///< the three-control-point (planar) variant was used

    [[nodiscard]] extrinsics pose() const noexcept { return {rotation, translation}; }
};

/// Pixel distances between the projections of object points under a pose and their image points.
struct reprojection_summary {
    double mean = 0;                 ///< mean distance over the points in front of the camera
    double rms = 0;                  ///< root mean square distance over the same points
    double max = 0;                  ///< largest distance
    std::size_t behind_camera = 0;   ///< points with Zs <= 0 (left out of mean, rms and max)
};

// The entry points. Header-only (the default) they are inline and defined below; with
// VIGIL_SEPARATE_COMPILATION (vigil::compiled, docs/building.md) they are only declared here and
// compiled once, in src/vigil_compiled.cpp.

/// EPnP pose (see the top of this file) of n >= 4 object points seen at `image_points` (pixels)
/// by a camera with intrinsics `k` (any skew; lens distortion must be removed beforehand).
/// Throws vigil::error naming the problem for every case of pnp_failure.
[[nodiscard]] VIGIL_ENGINE pnp_result solve_epnp(std::span<const vec3> object_points, std::span<const vec2> image_points,
                                                 const intrinsics& k, const epnp_options& options = {});
/// The same with image points as vigil::point<double> (e.g. landmarks from read_pts).
[[nodiscard]] VIGIL_ENGINE pnp_result solve_epnp(std::span<const vec3> object_points,
                                                 std::span<const point<double>> image_points, const intrinsics& k,
                                                 const epnp_options& options = {});

/// Like solve_epnp, but degenerate input gives no result (and `failure`, when given, says why)
/// instead of an exception: for per-frame use, where a bad frame is expected now and then.
[[nodiscard]] VIGIL_ENGINE std::optional<pnp_result> try_solve_epnp(std::span<const vec3> object_points,
                                                                    std::span<const vec2> image_points,
                                                                    const intrinsics& k, const epnp_options& options = {},
                                                                    pnp_failure* failure = nullptr);
[[nodiscard]] VIGIL_ENGINE std::optional<pnp_result> try_solve_epnp(std::span<const vec3> object_points,
                                                                    std::span<const point<double>> image_points,
                                                                    const intrinsics& k, const epnp_options& options = {},
                                                                    pnp_failure* failure = nullptr);

/// Pixel distances between K (R Pw + t) and the image points for a pose (points behind the camera
/// are counted, not measured). Throws vigil::error when the arrays differ in length.
[[nodiscard]] VIGIL_ENGINE reprojection_summary reprojection_error(std::span<const vec3> object_points,
                                                                   std::span<const vec2> image_points,
                                                                   const intrinsics& k, const extrinsics& pose);

#if VIGIL_DEFINE_ENGINES

namespace detail::epnp {

namespace dec = detail::decompositions;

[[nodiscard]] inline std::array<double, 2> image_xy(const vec2& p) noexcept { return {p[0], p[1]}; }
[[nodiscard]] inline std::array<double, 2> image_xy(const point<double>& p) noexcept { return {p.x, p.y}; }

template <std::size_t R, std::size_t C>
[[nodiscard]] bool all_finite(const fixed_matrix<double, R, C>& m) noexcept {
    return std::all_of(m.values.begin(), m.values.end(), [](double v) { return std::isfinite(v); });
}
/// Elements first..first+2 of v as a 3-vector (a control point inside the 3C-vector of all).
template <std::size_t N>
[[nodiscard]] vec3 segment3(const fixed_vector<double, N>& v, std::size_t first) noexcept {
    return {{v[first], v[first + 1], v[first + 2]}};
}

struct failure_report {
    pnp_failure code = pnp_failure::none;
    std::string message;
    bool set(pnp_failure c, std::string m) {
        code = c;
        message = "solve_epnp: " + std::move(m);
        return false;
    }
};

/// The object points' frame: centroid, principal axes (largest variance first), the control-point
/// distances k_i = sqrt(lambda_i / n) and the scatter matrix S = sum (Pw - c)(Pw - c)^T.
struct object_frame {
    vec3 centroid{};
    std::array<vec3, 3> axes{};
    std::array<double, 3> scale{};
    mat3 scatter{};
};

template <class ImagePoint>
[[nodiscard]] reprojection_summary reproject(std::span<const vec3> object, std::span<const ImagePoint> image,
                                             const intrinsics& k, const mat3& r, const vec3& t) {
    reprojection_summary s;
    double sum = 0, sum2 = 0;
    std::size_t front = 0;
    for (std::size_t i = 0; i < object.size(); ++i) {
        const vec3 pc = r * object[i] + t;
        if (!(pc[2] > 0)) {
            ++s.behind_camera;
            continue;
        }
        const double x = pc[0] / pc[2], y = pc[1] / pc[2];
        const auto [u, v] = image_xy(image[i]);
        const double du = k.fx * x + k.skew * y + k.cx - u, dv = k.fy * y + k.cy - v;
        const double d2 = du * du + dv * dv, d = std::sqrt(d2);
        sum += d;
        sum2 += d2;
        if (d > s.max) s.max = d;
        ++front;
    }
    if (front > 0) {
        s.mean = sum / static_cast<double>(front);
        s.rms = std::sqrt(sum2 / static_cast<double>(front));
    }
    return s;
}

/// EPnP with C control points: C = 4 (general position) or C = 3 (planar). `frame` holds the PCA.
template <std::size_t C, class ImagePoint>
bool solve_with_control_points(std::span<const vec3> object, std::span<const ImagePoint> image, const intrinsics& k,
                               const object_frame& frame, const epnp_options& options, pnp_result& out,
                               failure_report& why) {
    static_assert(C == 3 || C == 4);
    constexpr std::size_t dim = 3 * C;                // unknowns: C control points in the camera frame
    constexpr std::size_t pairs = C * (C - 1) / 2;    // distance constraints |cc_i - cc_j| = |cw_i - cw_j|
    constexpr std::size_t alpha_pairs = C * (C + 1) / 2;
    using vector_d = fixed_vector<double, dim>;
    using betas = fixed_vector<double, C>;
    using vector_p = fixed_vector<double, pairs>;
    const std::size_t n = object.size();

    // Step 2: M^T M = sum over points of (alpha alpha^T) (x) (a a^T + b b^T), a = (fx, s, cx - u),
    // b = (0, fy, cy - v). The 3x3 factor is Q0 + du Qu + dv Qv + (du^2 + dv^2) Qw with constant
    // matrices, so four sums of alpha_j alpha_l (times 1, du, dv, du^2 + dv^2) per pair (j, l) suffice.
    std::array<double, alpha_pairs> s0{}, su{}, sv{}, sw{};
    for (std::size_t i = 0; i < n; ++i) {
        const vec3 d = object[i] - frame.centroid;
        std::array<double, C> alpha{};
        alpha[0] = 1;
        for (std::size_t m = 1; m < C; ++m) {
            alpha[m] = dot(frame.axes[m - 1], d) / frame.scale[m - 1];
            alpha[0] -= alpha[m];
        }
        const auto [u, v] = image_xy(image[i]);
        const double du = k.cx - u, dv = k.cy - v, dw = du * du + dv * dv;
        std::size_t q = 0;
        for (std::size_t j = 0; j < C; ++j)
            for (std::size_t l = j; l < C; ++l, ++q) {
                const double aa = alpha[j] * alpha[l];
                s0[q] += aa;
                su[q] += aa * du;
                sv[q] += aa * dv;
                sw[q] += aa * dw;
            }
    }
    const mat3 q0{{k.fx * k.fx, k.fx * k.skew, 0, k.fx * k.skew, k.skew * k.skew + k.fy * k.fy, 0, 0, 0, 0}};
    const mat3 qu{{0, 0, k.fx, 0, 0, k.skew, k.fx, k.skew, 0}};
    const mat3 qv{{0, 0, 0, 0, 0, k.fy, 0, k.fy, 0}};
    const mat3 qw{{0, 0, 0, 0, 0, 0, 0, 0, 1}};
    fixed_matrix<double, dim, dim> mtm;
    {
        std::size_t q = 0;
        for (std::size_t j = 0; j < C; ++j)
            for (std::size_t l = j; l < C; ++l, ++q) {
                const mat3 block = s0[q] * q0 + su[q] * qu + sv[q] * qv + sw[q] * qw;
                for (std::size_t r = 0; r < 3; ++r)
                    for (std::size_t c = 0; c < 3; ++c) {
                        mtm(3 * j + r, 3 * l + c) = block(r, c);
                        mtm(3 * l + c, 3 * j + r) = block(r, c);
                    }
            }
    }

    // Step 3: the eigenvectors of the C smallest eigenvalues (sorted ascending).
    const auto eigen = dec::symmetric_eigen(mtm);
    if (!eigen.ok) return why.set(pnp_failure::no_solution, "the eigen-decomposition of M^T M failed");
    std::array<vector_d, C> null_vectors;
    for (std::size_t a = 0; a < C; ++a)
        for (std::size_t r = 0; r < dim; ++r) null_vectors[a][r] = eigen.vectors(r, a);

    // Control points in the object frame and the distance constraints.
    std::array<vec3, C> cw;
    cw[0] = frame.centroid;
    for (std::size_t m = 1; m < C; ++m) cw[m] = frame.centroid + frame.scale[m - 1] * frame.axes[m - 1];
    std::array<std::array<vec3, pairs>, C> dv;  // dv[a][p] = v_a[i] - v_a[j] for pair p = (i, j)
    vector_p rho;                               // |cw_i - cw_j|^2
    {
        std::size_t p = 0;
        for (std::size_t i = 0; i < C; ++i)
            for (std::size_t j = i + 1; j < C; ++j, ++p) {
                for (std::size_t a = 0; a < C; ++a)
                    dv[a][p] = segment3(null_vectors[a], 3 * i) - segment3(null_vectors[a], 3 * j);
                const vec3 d = cw[i] - cw[j];
                rho[p] = dot(d, d);
            }
    }
    // L beta_ab = rho: the linearised constraints, with the coefficient of beta_a beta_b being
    // dv_a . dv_a (a = b) or 2 dv_a . dv_b (a < b).
    const auto coefficient = [&](std::size_t p, std::size_t a, std::size_t b) {
        return (a == b ? 1.0 : 2.0) * dot(dv[a][p], dv[b][p]);
    };

    // Step 4, Gauss-Newton on f_p(beta) = |sum_a beta_a dv_a[p]|^2 - rho_p = 0 (paper Eq. 15):
    // Jacobian J_pa = 2 (sum_b beta_b dv_b[p]) . dv_a[p]. Keeps the iterate with the least residual.
    // The normal equations (J^T J) step = J^T r are C x C, solved by Cholesky after adding
    // 1e-14 trace to the diagonal (a start with some beta_a = 0 can make J^T J singular).
    const auto refine = [&](betas beta) {
        betas best = beta;
        double best_residual = std::numeric_limits<double>::infinity();
        for (int iteration = 0; iteration <= options.gauss_newton_iterations; ++iteration) {
            // plain loops on arrays (the fixed_matrix expressions made temporaries): the same sums
            // in the same order, so the same values
            double residual[pairs], jacobian[pairs][C], size2 = 0;
            for (std::size_t p = 0; p < pairs; ++p) {
                double d[3] = {0, 0, 0};
                for (std::size_t a = 0; a < C; ++a)
                    for (std::size_t i = 0; i < 3; ++i) d[i] += beta[a] * dv[a][p][i];
                double dd = 0;
                for (std::size_t i = 0; i < 3; ++i) dd += d[i] * d[i];
                residual[p] = rho[p] - dd;
                size2 += residual[p] * residual[p];
                for (std::size_t a = 0; a < C; ++a) {
                    double j = 0;
                    for (std::size_t i = 0; i < 3; ++i) j += d[i] * dv[a][p][i];
                    jacobian[p][a] = 2 * j;
                }
            }
            const double size = std::sqrt(size2);
            if (!std::isfinite(size)) break;
            // Converged when a step lowers the residual, but by less than 1e-9 of it: with noisy
            // points the minimum is not zero and Gauss-Newton approaches it linearly (the betas
            // then change by less than about sqrt(1e-9) of the minimum's scale). A step that
            // raises the residual does not stop the iteration: from a poor start Gauss-Newton
            // often climbs before it converges.
            const bool stalled = size < best_residual && size > best_residual * (1 - 1e-9);
            if (size < best_residual) {
                best_residual = size;
                best = beta;
            }
            if (iteration == options.gauss_newton_iterations || stalled) break;
            fixed_matrix<double, C, C> normal;  // J^T J, symmetric: the upper triangle mirrored
            betas gradient;                     // J^T r
            double trace = 0;
            for (std::size_t a = 0; a < C; ++a) {
                for (std::size_t b = a; b < C; ++b) {
                    double t = 0;
                    for (std::size_t p = 0; p < pairs; ++p) t += jacobian[p][a] * jacobian[p][b];
                    normal(a, b) = normal(b, a) = t;
                }
                double g = 0;
                for (std::size_t p = 0; p < pairs; ++p) g += jacobian[p][a] * residual[p];
                gradient[a] = g;
                trace += normal(a, a);
            }
            for (std::size_t a = 0; a < C; ++a) normal(a, a) += 1e-14 * trace + std::numeric_limits<double>::min();
            betas step;
            if (!dec::cholesky_solve(normal, gradient, step)) break;
            if (!all_finite(step)) break;
            beta = beta + step;
            // converged: Gauss-Newton near a zero-residual solution converges quadratically, the
            // error after this step is of the order of step^2
            if (norm(step) <= 1e-10 * norm(beta)) return beta;
        }
        return best;
    };

    // Step 5 for one set of betas: camera-frame control points, R and t by absolute orientation.
    // The camera-frame reconstruction of a point is Pc = cc0 + A (Pw - cw0) with
    // A = sum_m (cc_m - cc0) u_m^T / k_m, so the cross-covariance sum (Pc - cc0)(Pw - cw0)^T is
    // H = A S = sum_m (cc_m - cc0) (S u_m)^T / k_m, independent of n.
    struct candidate {
        mat3 r;
        vec3 t;
        reprojection_summary error;
        int beta_count = 0;
    };
    const auto pose_from = [&](const betas& beta, int beta_count) {
        std::array<vec3, C> cc;
        for (std::size_t j = 0; j < C; ++j) {
            cc[j] = vec3{};
            for (std::size_t a = 0; a < C; ++a) cc[j] = cc[j] + beta[a] * segment3(null_vectors[a], 3 * j);
        }
        if (cc[0][2] < 0)  // the sign of the betas: the centroid must be in front of the camera
            for (auto& c : cc) c = -c;
        mat3 h{};
        for (std::size_t m = 1; m < C; ++m) {
            const vec3 d = cc[m] - cc[0], su_m = frame.scatter * frame.axes[m - 1];
            for (std::size_t i = 0; i < 3; ++i)
                for (std::size_t j = 0; j < 3; ++j) h(i, j) += d[i] * su_m[j] / frame.scale[m - 1];
        }
        candidate c;
        c.beta_count = beta_count;
        const dec::svd3_result svd = dec::svd3(h);
        if (!svd.ok) {  // not finite: the caller skips it
            c.r.values.fill(std::numeric_limits<double>::quiet_NaN());
            return c;
        }
        mat3 fix = mat3::identity();
        if (determinant(svd.u * transpose(svd.v)) < 0) fix(2, 2) = -1;  // no reflection
        c.r = svd.u * fix * transpose(svd.v);
        c.t = cc[0] - c.r * frame.centroid;
        c.error = reproject(object, image, k, c.r, c.t);
        return c;
    };

    // The initial betas (paper Sect. 3.3): N = 1 closed form, N = 2 and N = 3 by linearisation,
    // and the approximations OpenCV uses for N = 3 (five unknowns) and N = 4 (planar N = 3).
    // Each start is refined by Gauss-Newton; the start decides which local solution it reaches,
    // so all are tried and the reprojection error decides.
    constexpr std::size_t starts = C == 4 ? 5 : 3;
    std::array<betas, starts> initial{};
    std::array<int, starts> start_n{};
    const auto from_squares = [](double b00) { return std::sqrt(std::abs(b00)); };
    const auto signed_root = [](double b0a, double baa) { return (b0a < 0 ? -1.0 : 1.0) * std::sqrt(std::abs(baa)); };
    std::size_t s = 0;
    {  // N = 1: beta = sum |dv_0| |cw_i - cw_j| / sum |dv_0|^2
        double num = 0, den = 0;
        for (std::size_t p = 0; p < pairs; ++p) {
            const double len = norm(dv[0][p]);
            num += len * std::sqrt(rho[p]);
            den += len * len;
        }
        initial[s][0] = den > 0 ? num / den : 0;
        start_n[s++] = 1;
    }
    // The linearised system of the products b_ab = beta_a beta_b listed in `unknowns`: one row per
    // pair of control points, one column per unknown.
    using product = std::array<std::size_t, 2>;
    const auto system_of = [&]<std::size_t U>(const std::array<product, U>& unknowns) {
        fixed_matrix<double, pairs, U> l;
        for (std::size_t p = 0; p < pairs; ++p)
            for (std::size_t u = 0; u < U; ++u) l(p, u) = coefficient(p, unknowns[u][0], unknowns[u][1]);
        return l;
    };
    {  // N = 2: unknowns (b00, b01, b11), beta_0 = sqrt b00, beta_1 = sign(b01) sqrt b11
        const vec3 x = dec::least_squares(system_of(std::array{product{0, 0}, product{0, 1}, product{1, 1}}), rho);
        initial[s][0] = from_squares(x[0]);
        initial[s][1] = signed_root(x[1], x[2]);
        start_n[s++] = 2;
    }
    if constexpr (C == 4) {
        {  // N = 3: unknowns (b00, b01, b11, b02, b12, b22), six equations
            const fixed_vector<double, 6> x = dec::least_squares(
                system_of(std::array{product{0, 0}, product{0, 1}, product{1, 1}, product{0, 2}, product{1, 2}, product{2, 2}}), rho);
            initial[s][0] = from_squares(x[0]);
            initial[s][1] = signed_root(x[1], x[2]);
            initial[s][2] = signed_root(x[3], x[5]);
            start_n[s++] = 3;
        }
        {  // N = 3 as OpenCV: unknowns (b00, b01, b11, b02, b12), beta_2 = b02 / beta_0
            const fixed_vector<double, 5> x = dec::least_squares(
                system_of(std::array{product{0, 0}, product{0, 1}, product{1, 1}, product{0, 2}, product{1, 2}}), rho);
            initial[s][0] = from_squares(x[0]);
            initial[s][1] = signed_root(x[1], x[2]);
            initial[s][2] = initial[s][0] > 0 ? x[3] / initial[s][0] : 0;
            start_n[s++] = 3;
        }
    }
    {  // N = C: unknowns (b00, b01, .., b0(C-1)) only, beta_0 = sqrt b00, beta_a = b0a / beta_0
        fixed_matrix<double, pairs, C> l;
        for (std::size_t p = 0; p < pairs; ++p)
            for (std::size_t a = 0; a < C; ++a) l(p, a) = coefficient(p, 0, a);
        const betas x = dec::least_squares(l, rho);
        initial[s][0] = from_squares(x[0]);
        for (std::size_t a = 1; a < C; ++a) initial[s][a] = initial[s][0] > 0 ? x[a] / initial[s][0] : 0;
        start_n[s++] = static_cast<int>(C);
    }

    std::optional<candidate> best;
    std::size_t fewest_behind = n + 1;
    bool any_finite = false;
    std::array<betas, starts> tried;
    std::size_t tried_count = 0;
    for (std::size_t i = 0; i < starts; ++i) {
        if (!all_finite(initial[i])) continue;
        const betas beta = refine(initial[i]);
        if (!all_finite(beta)) continue;
        bool seen = false;  // different starts often reach the same betas (up to the sign; within the
                            // convergence test's reach, 1e-6)
        for (std::size_t j = 0; j < tried_count && !seen; ++j)
            seen = std::min(norm(beta - tried[j]), norm(beta + tried[j])) <= 1e-6 * norm(beta);
        if (seen) continue;
        tried[tried_count++] = beta;
        const candidate c = pose_from(beta, start_n[i]);
        if (!all_finite(c.r) || !all_finite(c.t) || !std::isfinite(c.error.mean)) continue;
        any_finite = true;
        fewest_behind = std::min(fewest_behind, c.error.behind_camera);
        if (c.error.behind_camera > 0) continue;
        if (!best || c.error.mean < best->error.mean) best = c;
    }
    if (!best) {
        if (!any_finite) return why.set(pnp_failure::no_solution, "no EPnP solution is finite");
        return why.set(pnp_failure::behind_camera,
                       "every EPnP solution puts object points behind the camera (Zs <= 0; at least " +
                           std::to_string(fewest_behind) + " of " + std::to_string(n) +
                           "): the correspondences are inconsistent with a camera in front of the points");
    }
    if (!(best->error.mean <= options.max_reprojection_error))
        return why.set(pnp_failure::poor_fit, "the best pose reprojects with a mean error of " +
                                                  std::to_string(best->error.mean) + " px, more than the " +
                                                  std::to_string(options.max_reprojection_error) + " px allowed");
    out.rotation = best->r;
    out.translation = best->t;
    out.reprojection_error = best->error.mean;
    out.rms_reprojection_error = best->error.rms;
    out.beta_count = best->beta_count;
    out.planar = C == 3;
    return true;
}

template <class ImagePoint>
bool solve(std::span<const vec3> object, std::span<const ImagePoint> image, const intrinsics& k,
           const epnp_options& options, pnp_result& out, failure_report& why) {
    const auto finite_nonnegative = [](double x) { return std::isfinite(x) && x >= 0; };
    if (!finite_nonnegative(options.planar_threshold) || !finite_nonnegative(options.collinear_threshold) ||
        !finite_nonnegative(options.image_collinear_threshold) || options.gauss_newton_iterations < 0 ||
        std::isnan(options.max_reprojection_error) || options.max_reprojection_error < 0)
        return why.set(pnp_failure::invalid_options,
                       "thresholds must be finite and >= 0, max_reprojection_error >= 0 and "
                       "gauss_newton_iterations >= 0");
    const std::size_t n = object.size();
    if (image.size() != n)
        return why.set(pnp_failure::size_mismatch, std::to_string(n) + " object points but " +
                                                       std::to_string(image.size()) +
                                                       " image points; expected one image point per object point");
    if (n < epnp_min_points)
        return why.set(pnp_failure::too_few_points,
                       "EPnP needs at least 4 correspondences, got " + std::to_string(n));
    if (!std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) || !std::isfinite(k.cy) ||
        !std::isfinite(k.skew) || k.fx == 0 || k.fy == 0)
        return why.set(pnp_failure::singular_intrinsics,
                       "the camera matrix K is singular or not finite (fx = " + std::to_string(k.fx) +
                           ", fy = " + std::to_string(k.fy) + "); expected finite elements and fx, fy != 0");
    for (std::size_t i = 0; i < n; ++i) {
        const vec3& p = object[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
            return why.set(pnp_failure::not_finite, "object point " + std::to_string(i) + " is not finite");
        const auto [u, v] = image_xy(image[i]);
        if (!std::isfinite(u) || !std::isfinite(v))
            return why.set(pnp_failure::not_finite, "image point " + std::to_string(i) + " is not finite");
    }

    // Step 1: PCA of the object points.
    object_frame frame;
    for (std::size_t i = 0; i < n; ++i) frame.centroid = frame.centroid + object[i];
    for (double& c : frame.centroid.values) c /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
        const vec3 d = object[i] - frame.centroid;
        for (std::size_t r = 0; r < 3; ++r)
            for (std::size_t c = 0; c < 3; ++c) frame.scatter(r, c) += d[r] * d[c];
    }
    const auto pca = decompositions::symmetric_eigen(frame.scatter);
    if (!pca.ok) return why.set(pnp_failure::no_solution, "the PCA of the object points failed");
    const vec3& lambda = pca.values;  // ascending
    if (!(lambda[2] > 0)) return why.set(pnp_failure::coincident_points, "all " + std::to_string(n) + " object points coincide");
    const double width = std::sqrt(std::max(lambda[1], 0.0) / lambda[2]);
    const double thickness = std::sqrt(std::max(lambda[0], 0.0) / lambda[2]);
    if (width < options.collinear_threshold)
        return why.set(pnp_failure::collinear_points,
                       "the object points are collinear (width / extent = " + std::to_string(width) +
                           "); the rotation about their line cannot be recovered");
    const bool planar = thickness < options.planar_threshold;
    if (planar) {  // at least 4 distinct points in the plane (with 3, P3P has up to 4 solutions)
        std::array<std::size_t, 4> distinct{};
        std::size_t count = 0;
        const double same2 = 1e-24 * lambda[2] / static_cast<double>(n);
        for (std::size_t i = 0; i < n && count < 4; ++i) {
            bool is_new = true;
            for (std::size_t j = 0; j < count && is_new; ++j) {
                const vec3 d = object[i] - object[distinct[j]];
                if (dot(d, d) <= same2) is_new = false;
            }
            if (is_new) distinct[count++] = i;
        }
        if (count < 4)
            return why.set(pnp_failure::too_few_distinct_points,
                           "the planar object points hold only " + std::to_string(count) +
                               " distinct points (repeated points); EPnP needs at least 4");
    }
    {  // the image points must span the image plane
        double mu = 0, mv = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const auto [u, v] = image_xy(image[i]);
            mu += u;
            mv += v;
        }
        mu /= static_cast<double>(n);
        mv /= static_cast<double>(n);
        double a = 0, b = 0, c = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const auto [u, v] = image_xy(image[i]);
            a += (u - mu) * (u - mu);
            b += (u - mu) * (v - mv);
            c += (v - mv) * (v - mv);
        }
        const double largest = 0.5 * (a + c) + std::hypot(0.5 * (a - c), b);
        const double smallest = largest > 0 ? std::max(a * c - b * b, 0.0) / largest : 0.0;
        const double ratio = largest > 0 ? std::sqrt(smallest / largest) : 0.0;
        if (ratio < options.image_collinear_threshold)
            return why.set(pnp_failure::collinear_image_points,
                           "the image points are collinear (width / extent = " + std::to_string(ratio) +
                               "): the camera sees the object plane edge-on, or the points do not match");
    }
    for (std::size_t m = 0; m < 3; ++m) {
        for (std::size_t r = 0; r < 3; ++r) frame.axes[m][r] = pca.vectors(r, 2 - m);
        frame.scale[m] = std::sqrt(std::max(lambda[2 - m], 0.0) / static_cast<double>(n));
    }
    if (planar) return solve_with_control_points<3>(object, image, k, frame, options, out, why);
    return solve_with_control_points<4>(object, image, k, frame, options, out, why);
}

/// solve() for the public entry points below: the pose, or vigil::error naming the problem.
template <class ImagePoint>
pnp_result solve_or_throw(std::span<const vec3> object, std::span<const ImagePoint> image, const intrinsics& k,
                          const epnp_options& options) {
    pnp_result result;
    failure_report why;
    if (!solve(object, image, k, options, result, why)) fail(why.message);
    return result;
}

/// solve() for the public entry points below: the pose, or nothing, and the reason in `failure`.
template <class ImagePoint>
std::optional<pnp_result> try_solve(std::span<const vec3> object, std::span<const ImagePoint> image,
                                    const intrinsics& k, const epnp_options& options, pnp_failure* failure) {
    pnp_result result;
    failure_report why;
    const bool ok = solve(object, image, k, options, result, why);
    if (failure) *failure = why.code;
    if (!ok) return std::nullopt;
    return result;
}

}  // namespace detail::epnp

VIGIL_ENGINE pnp_result solve_epnp(std::span<const vec3> object_points, std::span<const vec2> image_points,
                                const intrinsics& k, const epnp_options& options) {
    return detail::epnp::solve_or_throw(object_points, image_points, k, options);
}
VIGIL_ENGINE pnp_result solve_epnp(std::span<const vec3> object_points, std::span<const point<double>> image_points,
                                const intrinsics& k, const epnp_options& options) {
    return detail::epnp::solve_or_throw(object_points, image_points, k, options);
}
VIGIL_ENGINE std::optional<pnp_result> try_solve_epnp(std::span<const vec3> object_points,
                                                   std::span<const vec2> image_points, const intrinsics& k,
                                                   const epnp_options& options, pnp_failure* failure) {
    return detail::epnp::try_solve(object_points, image_points, k, options, failure);
}
VIGIL_ENGINE std::optional<pnp_result> try_solve_epnp(std::span<const vec3> object_points,
                                                   std::span<const point<double>> image_points, const intrinsics& k,
                                                   const epnp_options& options, pnp_failure* failure) {
    return detail::epnp::try_solve(object_points, image_points, k, options, failure);
}
VIGIL_ENGINE reprojection_summary reprojection_error(std::span<const vec3> object_points,
                                                  std::span<const vec2> image_points, const intrinsics& k,
                                                  const extrinsics& pose) {
    if (object_points.size() != image_points.size())
        fail("reprojection_error: " + std::to_string(object_points.size()) + " object points but " +
             std::to_string(image_points.size()) + " image points");
    return detail::epnp::reproject(object_points, image_points, k, pose.rotation, pose.translation);
}

#endif  // VIGIL_DEFINE_ENGINES

}  // namespace vigil::inline VIGIL_ABI
