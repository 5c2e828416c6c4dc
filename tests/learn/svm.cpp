// Tests of vigil/learn/svm.hpp: the analytic hard-margin solution, the minimum of Eq. 4.9 found by an
// independent exhaustive search, determinism, bad input, and HOG + linear SVM on GTI car patches.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "error_forms.hpp"
#include "test_data.hpp"
#include "vigil/learn/hog.hpp"
#include "vigil/learn/svm.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#endif

TEST_CASE("SVM: separable symmetric data give the analytic maximum margin (Eq. 4.5-4.7)", "[learn][svm]") {
    // Positives (2,0), (3,1), (3,-1); negatives mirrored. The widest gap is between x = -2 and x = 2:
    // w = (1/2, 0), b = 0, margin 2/|w| = 4, and y (w.x + b) >= 1 for all (Eq. 4.7). In the dual the
    // support vectors (+-2, 0) have alpha = 1/8 <= C = 1/(2 lambda m) for lambda <= 2/3; the offset
    // is 0 by symmetry, so the bias feature's penalty changes nothing.
    const std::vector<double> x = {2, 0, 3, 1, 3, -1, -2, 0, -3, 1, -3, -1};
    const std::vector<int> y = {1, 1, 1, -1, -1, -1};
    vigil::svm_options o;
    o.lambda = 0.01;
    o.tolerance = 1e-9;
    o.max_passes = 100000;
    const auto svm = vigil::train_linear_svm(x, 2, y, o);
    CHECK(svm.converged);
    CHECK(svm.weights()[0] == Approx(0.5).margin(1e-6));
    CHECK(svm.weights()[1] == Approx(0.0).margin(1e-6));
    CHECK(svm.bias() == Approx(0.0).margin(1e-6));
    CHECK(svm.margin() == Approx(4.0).epsilon(1e-5));
    for (int i = 0; i < 6; ++i) {
        const std::span<const double> xi(&x[static_cast<std::size_t>(2 * i)], 2);
        CHECK(svm.predict(xi) == y[static_cast<std::size_t>(i)]);
        CHECK(y[static_cast<std::size_t>(i)] * svm.decision(xi) >= 1 - 1e-5);
    }
    // d1 = d2 = 1/|w| = 2: the support vector (2,0) lies on w.x + b = 1, at distance 2 from the plane.
    CHECK(svm.distance(std::span<const double>(&x[0], 2)) == Approx(2.0).epsilon(1e-5));
    // Eq. 4.9 at the optimum: no hinge loss, lambda |w|^2 = 0.01 * 0.25.
    CHECK(vigil::svm_error(svm, std::span<const double>(x), 2, std::span<const int>(y), 0.01) ==
          Approx(0.0025).epsilon(1e-4));
}

namespace {

// The objective the solver minimises: Eq. 4.9 plus lambda (b / B)^2 (svm_options::bias_feature).
double objective(const std::vector<double>& x, const std::vector<int>& y, double w, double b, double lambda, double B) {
    double h = 0;
    for (std::size_t i = 0; i < x.size(); ++i) h += std::max(0.0, 1 - y[i] * (w * x[i] + b));
    return h / static_cast<double>(x.size()) + lambda * (w * w + b * b / (B * B));
}

// Ternary search of a convex function on [lo, hi].
template <class F>
double argmin(F f, double lo, double hi) {
    for (int it = 0; it < 200; ++it) {
        const double a = lo + (hi - lo) / 3, c = hi - (hi - lo) / 3;
        if (f(a) < f(c)) hi = c;
        else lo = a;
    }
    return (lo + hi) / 2;
}

}  // namespace

TEST_CASE("SVM: overlapping 1D classes, minimum of the error function found by exhaustive search", "[learn][svm]") {
    // Not separable (-0.2 is positive, 0.8 negative): hinge losses and the margin term compete.
    const std::vector<double> x = {0.5, 1.0, 1.5, 2.0, 3.0, -0.2, -1.0, -1.5, -0.5, 0.8, -2.5, -3.0};
    const std::vector<int> y = {1, 1, 1, 1, 1, 1, -1, -1, -1, -1, -1, -1};
    for (double B : {1.0, 3.0}) {
        const double lambda = 0.05;
        // Truth: min over w of (min over b), both convex (strictly, by the quadratic terms).
        auto best_b = [&](double w) { return argmin([&](double b) { return objective(x, y, w, b, lambda, B); }, -20, 20); };
        const double w_true = argmin([&](double w) { return objective(x, y, w, best_b(w), lambda, B); }, -20, 20);
        const double b_true = best_b(w_true);

        vigil::svm_options o;
        o.lambda = lambda;
        o.bias_feature = B;
        o.tolerance = 1e-10;
        o.max_passes = 1000000;
        const auto svm = vigil::train_linear_svm(x, 1, y, o);
        INFO("B = " << B << ": truth w " << w_true << " b " << b_true << ", ours w " << svm.weights()[0] << " b "
                    << svm.bias() << " after " << svm.passes << " passes");
        CHECK(svm.converged);
        CHECK(svm.weights()[0] == Approx(w_true).margin(1e-5));
        CHECK(svm.bias() == Approx(b_true).margin(1e-5));
        CHECK(objective(x, y, svm.weights()[0], svm.bias(), lambda, B) ==
              Approx(objective(x, y, w_true, b_true, lambda, B)).epsilon(1e-8));
    }
}

TEST_CASE("SVM: deterministic, fixed order and shuffled order agree at convergence", "[learn][svm]") {
    std::vector<double> x;
    std::vector<int> y;
    for (int i = 0; i < 60; ++i) {
        const double t = i * 0.37;
        x.push_back(std::sin(t) * 2 + (i % 2 ? 1.2 : -1.2));
        x.push_back(std::cos(t * 1.7));
        x.push_back(i * 0.01);
        y.push_back(i % 2 ? 1 : -1);
    }
    vigil::svm_options o;
    o.tolerance = 1e-9;
    o.lambda = 1e-2;
    o.max_passes = 100000;
    const auto a = vigil::train_linear_svm(x, 3, y, o);
    const auto b = vigil::train_linear_svm(x, 3, y, o);
    CHECK(std::vector<double>(a.weights().begin(), a.weights().end()) ==
          std::vector<double>(b.weights().begin(), b.weights().end()));
    o.shuffle = false;
    const auto c = vigil::train_linear_svm(x, 3, y, o);
    // The strictly convex objective has one minimiser, whatever the coordinate order.
    for (std::size_t j = 0; j < 3; ++j) CHECK(c.weights()[j] == Approx(a.weights()[j]).margin(1e-5));
    CHECK(c.bias() == Approx(a.bias()).margin(1e-5));
}

TEST_CASE("SVM: the convergence report", "[learn][svm]") {
    // Overlapping classes need many passes to reach 1e-12; one pass cannot.
    const std::vector<double> x = {0.5, 1.0, -0.2, -1.0, 0.8, -0.5};
    const std::vector<int> y = {1, 1, 1, -1, -1, -1};
    vigil::svm_options o;
    o.tolerance = 1e-12;
    o.max_passes = 1;
    const auto one = vigil::train_linear_svm(x, 1, y, o);
    CHECK(one.passes == 1);
    CHECK_FALSE(one.converged);
    CHECK(one.violation >= 1e-12);
    o.max_passes = 100000;
    const auto many = vigil::train_linear_svm(x, 1, y, o);
    CHECK(many.converged);
    CHECK(many.violation < 1e-12);
    // Without shrinking the same optimum (one minimiser of a strictly convex objective).
    o.shrinking = false;
    const auto plain = vigil::train_linear_svm(x, 1, y, o);
    CHECK(plain.weights()[0] == Approx(many.weights()[0]).margin(1e-8));
    CHECK(plain.bias() == Approx(many.bias()).margin(1e-8));
    // bias_feature = 0 fixes b = 0.
    o.bias_feature = 0;
    CHECK(vigil::train_linear_svm(x, 1, y, o).bias() == 0.0);
}

TEST_CASE("SVM: bad input gets a clear vigil::error", "[learn][svm]") {
    const std::vector<double> x = {1, 2, 3, 4};
    CHECK_THROWS_WITH(vigil::train_linear_svm(std::vector<double>{}, 2, std::vector<int>{}), Catch::Contains("no samples"));
    CHECK_THROWS_WITH(vigil::train_linear_svm(x, 2, std::vector<int>{1}), Catch::Contains("1 labels for 2 samples"));
    CHECK_THROWS_WITH(vigil::train_linear_svm(x, 2, std::vector<int>{1, 0}), Catch::Contains("expected +1 or -1"));
    CHECK_THROWS_WITH(vigil::train_linear_svm(x, 2, std::vector<int>{1, 1}), Catch::Contains("both classes"));
    CHECK_THROWS_WITH(vigil::train_linear_svm(x, 3, std::vector<int>{1, -1}), Catch::Contains("not a multiple"));
    auto bad = x;
    bad[3] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(vigil::train_linear_svm(bad, 2, std::vector<int>{1, -1}), Catch::Contains("not finite"));
    vigil::svm_options o;
    o.lambda = 0;
    CHECK_THROWS_WITH(vigil::train_linear_svm(x, 2, std::vector<int>{1, -1}, o), Catch::Contains("lambda"));
    const auto svm = vigil::train_linear_svm(x, 2, std::vector<int>{1, -1});
    CHECK_THROWS_WITH(svm.decision(std::vector<double>{1.0}), Catch::Contains("1 values, the model 2"));
    const vigil::linear_svm zero(std::vector<double>{0.0, 0.0}, 1.0);
    CHECK(zero.margin() == std::numeric_limits<double>::infinity());
    CHECK_THROWS_AS(zero.distance(std::span<const double>(x.data(), 2)), vigil::error);
}

TEST_CASE("SVM: try_train_linear_svm returns the errors train_linear_svm throws, and the same model", "[learn][svm]") {
    const std::vector<double> x = {1, 2, 3, 4};
    const std::vector<int> one_class{1, 1};
    vigil_test::same_failure(vigil::try_train_linear_svm(x, 2, one_class), [&] { return vigil::train_linear_svm(x, 2, one_class); },
                             "train_linear_svm: all labels are equal");
    auto bad = x;
    bad[3] = std::numeric_limits<double>::quiet_NaN();
    const std::vector<int> labels{1, -1};
    vigil_test::same_failure(vigil::try_train_linear_svm(bad, 2, labels), [&] { return vigil::train_linear_svm(bad, 2, labels); },
                             "train_linear_svm: feature 1 of sample 1 is not finite");
    vigil::svm_options o;
    o.max_passes = 0;
    vigil_test::same_failure(vigil::try_train_linear_svm(x, 2, labels, o), [&] { return vigil::train_linear_svm(x, 2, labels, o); },
                             "max_passes");
    const auto tried = vigil::try_train_linear_svm(x, 2, labels);
    REQUIRE(tried);
    const auto plain = vigil::train_linear_svm(x, 2, labels);
    CHECK(tried->weights()[0] == plain.weights()[0]);
    CHECK(tried->weights()[1] == plain.weights()[1]);
    CHECK(tried->bias() == plain.bias());
}

#if VIGIL_HAVE_OPENCV
namespace {

// The PNG files of one GTI folder in the order of the number in their names (frame order).
std::vector<std::filesystem::path> frames(const std::filesystem::path& folder) {
    std::vector<std::pair<long, std::filesystem::path>> v;
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
        if (e.path().extension() != ".png") continue;
        const std::string s = e.path().stem().string();
        const auto digits = s.find_first_of("0123456789");
        v.emplace_back(digits == std::string::npos ? -1 : std::stol(s.substr(digits)), e.path());
    }
    std::sort(v.begin(), v.end());
    std::vector<std::filesystem::path> out;
    for (auto& [n, p] : v) out.push_back(p);
    return out;
}

}  // namespace
#endif

TEST_CASE("SVM: HOG + linear SVM tells GTI car patches from road background", "[learn][svm][hog][data]") {
#if VIGIL_HAVE_OPENCV
    const auto root = vigil_test::data_file("gti_vehicle_patches_64");
    if (!root) return;
    // A few hundred patches: every 10th frame of each folder. Consecutive frames are near copies,
    // so the split is by runs: of the kept frames, runs of 10 (= 100 original frames), every 5th run
    // is the test set.
    const std::pair<const char*, int> folders[] = {{"vehicles/GTI_Far", 1}, {"vehicles/GTI_Left", 1},
                                                   {"vehicles/GTI_MiddleClose", 1}, {"vehicles/GTI_Right", 1},
                                                   {"non-vehicles/GTI", -1}};
    const vigil::hog hog(vigil::hog_parameters::book({64, 64}));
    std::vector<float> train, test;
    std::vector<int> train_y, test_y;
    for (const auto& [folder, label] : folders) {
        const auto files = frames(*root / folder);
        REQUIRE(files.size() > 100);
        for (std::size_t i = 0, kept = 0; i < files.size(); i += 10, ++kept) {
            const cv::Mat grey = cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE);
            REQUIRE(grey.size() == cv::Size(64, 64));
            const auto d = hog.compute(vigil::image_view<const vigil::gray8>(grey.ptr<vigil::gray8>(), 64, 64,
                                                                             vigil::byte_stride(grey.step)));
            const bool is_test = (kept / 10) % 5 == 4;
            (is_test ? test : train).insert((is_test ? test : train).end(), d.begin(), d.end());
            (is_test ? test_y : train_y).push_back(label);
        }
    }
    const std::size_t dim = hog.descriptor_size();
    REQUIRE(train_y.size() > 400);
    REQUIRE(test_y.size() > 100);
    vigil::svm_options o;
    o.lambda = 1e-3;
    const auto svm = vigil::train_linear_svm(train, dim, train_y, o);
    std::size_t correct = 0;
    for (std::size_t i = 0; i < test_y.size(); ++i)
        correct += svm.predict(std::span<const float>(&test[i * dim], dim)) == test_y[i];
    const double accuracy = static_cast<double>(correct) / static_cast<double>(test_y.size());
    INFO("train " << train_y.size() << ", test " << test_y.size() << ", accuracy " << accuracy << ", passes "
                  << svm.passes);
    CHECK(svm.converged);
    // Conservative bound (the full-set run in bench/bench_learn.cpp states the measured accuracy).
    CHECK(accuracy >= 0.90);
#else
    vigil_test::skipped("OpenCV not installed (imread for the GTI patches)");
#endif
}
