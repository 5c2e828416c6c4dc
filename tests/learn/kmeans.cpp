// Tests of vigil/learn/kmeans.hpp: the book's Table 4.1 example iteration by iteration
// (Eq. 4.23-4.31), agreement with cv::kmeans from the same initial labels, seeding, bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "error_forms.hpp"
#include "test_data.hpp"
#include "vigil/learn/kmeans.hpp"

#if VIGIL_HAVE_OPENCV
#include <opencv2/core.hpp>
#endif


namespace {

// Table 4.1: four data items in a 2D feature space.
const std::vector<double> table_4_1 = {1.0, 1.0, 2.0, 1.0, 4.0, 3.0, 5.0, 4.0};

// Deterministic test data: three blobs, generated with a linear congruential generator and the
// Box-Muller transform so that the values are the same on every machine.
std::vector<double> three_blobs(std::size_t per_blob, double spread) {
    std::uint64_t state = 12345;
    auto uniform = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
    };
    auto normal = [&] { return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); };
    const double centres[3][2] = {{0, 0}, {6, 1}, {2, 5}};
    std::vector<double> v;
    for (std::size_t i = 0; i < per_blob; ++i)
        for (const auto& c : centres) {
            v.push_back(c[0] + spread * normal());
            v.push_back(c[1] + spread * normal());
        }
    return v;
}

}  // namespace

TEST_CASE("k-means: Table 4.1 worked example, iteration by iteration (Eq. 4.23-4.31)", "[learn][kmeans]") {
    // Fig. 4.19 left: initial means mu_1 = [1,1], mu_2 = [2,1].
    const std::vector<double> mu1 = {1.0, 1.0, 2.0, 1.0};

    // Eq. 4.23: D1 = [0 1 3.61 5; 1 0 2.83 4.24] (e.g. item 3 to mu_2: sqrt(2^2 + 2^2) = 2.83).
    const auto d1 = vigil::distance_matrix(table_4_1, 2, mu1);
    const double d1_book[] = {0, 1, 3.61, 5, 1, 0, 2.83, 4.24};
    for (int i = 0; i < 8; ++i) CHECK(d1[static_cast<std::size_t>(i)] == Approx(d1_book[i]).margin(0.005));
    // Eq. 4.24: G1 = [1 0 0 0; 0 1 1 1].
    const auto g1 = vigil::kmeans_assign(table_4_1, 2, mu1);
    CHECK(g1 == std::vector<int>{0, 1, 1, 1});
    // Eq. 4.25: mu_1 = [1,1] unchanged, mu_2 = [(2+4+5)/3, (1+3+4)/3] = [3.67, 2.67]
    // (the OCR prints "1.38" for 11/3 = 3.67; D2 below confirms 3.67).
    const auto mu2 = vigil::kmeans_update(table_4_1, 2, g1, mu1);
    CHECK(mu2[0] == Approx(1.0));
    CHECK(mu2[1] == Approx(1.0));
    CHECK(mu2[2] == Approx(11.0 / 3));
    CHECK(mu2[3] == Approx(8.0 / 3));

    // Eq. 4.26: D2 = [0 1 3.61 5; 3.14 2.36 0.47 1.89].
    const auto d2 = vigil::distance_matrix(table_4_1, 2, mu2);
    const double d2_book[] = {0, 1, 3.61, 5, 3.14, 2.36, 0.47, 1.89};
    for (int i = 0; i < 8; ++i) CHECK(d2[static_cast<std::size_t>(i)] == Approx(d2_book[i]).margin(0.005));
    // Eq. 4.27: G2 = [1 1 0 0; 0 0 1 1].
    const auto g2 = vigil::kmeans_assign(table_4_1, 2, mu2);
    CHECK(g2 == std::vector<int>{0, 0, 1, 1});
    // Eq. 4.28-4.29: mu_1 = [1.5, 1], mu_2 = [4.5, 3.5].
    const auto mu3 = vigil::kmeans_update(table_4_1, 2, g2, mu2);
    CHECK(mu3 == std::vector<double>{1.5, 1.0, 4.5, 3.5});

    // Eq. 4.30 (OCR "0.5 0.5 3.20 4.61 / 14.33.540.71 0.71" read as 4.30 3.54 0.71 0.71).
    const auto d3 = vigil::distance_matrix(table_4_1, 2, mu3);
    const double d3_book[] = {0.5, 0.5, 3.20, 4.61, 4.30, 3.54, 0.71, 0.71};
    for (int i = 0; i < 8; ++i) CHECK(d3[static_cast<std::size_t>(i)] == Approx(d3_book[i]).margin(0.005));
    // Eq. 4.31: G3 = G2, so the process stops.
    CHECK(vigil::kmeans_assign(table_4_1, 2, mu3) == g2);

    // The whole algorithm from the same initial means: three assignment steps, final means of Eq. 4.28-4.29.
    const auto r = vigil::kmeans(table_4_1, 2, mu1);
    CHECK(r.iterations == 3);
    CHECK(r.converged);
    CHECK(r.labels == std::vector<int>{0, 0, 1, 1});
    CHECK(r.centres == std::vector<double>{1.5, 1.0, 4.5, 3.5});
    // Eq. 4.19 by hand: 4 items each at distance 0.5 or sqrt(0.5): 0.25 + 0.25 + 0.5 + 0.5 = 1.5.
    CHECK(r.compactness == Approx(1.5));
}

TEST_CASE("k-means: ties go to the smaller cluster index (Step 2)", "[learn][kmeans]") {
    // Item [1.5, 0] is at distance 1.5 from both means [0,0] and [3,0].
    const std::vector<double> data = {1.5, 0.0};
    const std::vector<double> centres = {0, 0, 3, 0};
    CHECK(vigil::kmeans_assign(data, 2, centres) == std::vector<int>{0});
    const std::vector<double> swapped = {3, 0, 0, 0};
    CHECK(vigil::kmeans_assign(data, 2, swapped) == std::vector<int>{0});
}

TEST_CASE("k-means: Forgy and k-means++ seeding recover three separated blobs", "[learn][kmeans]") {
    const auto data = three_blobs(100, 0.5);
    for (auto init : {vigil::kmeans_init::forgy, vigil::kmeans_init::plus_plus}) {
        vigil::kmeans_options o;
        o.init = init;
        o.seed = 7;
        const auto r = vigil::kmeans(data, 2, 3, o);
        REQUIRE(r.converged);
        // Each true blob centre has a found centre within 0.2 (3 standard errors of the mean
        // would be 3 * 0.5 / sqrt(100) = 0.15 per coordinate).
        const double truth[3][2] = {{0, 0}, {6, 1}, {2, 5}};
        for (const auto& t : truth) {
            double best = 1e9;
            for (std::size_t i = 0; i < 3; ++i)
                best = std::min(best, std::hypot(r.centre(i)[0] - t[0], r.centre(i)[1] - t[1]));
            CHECK(best < 0.2);
        }
        // Items of one blob share a label: the data is interleaved blob 0, 1, 2, 0, 1, 2, ...
        for (std::size_t i = 3; i < r.labels.size(); ++i) CHECK(r.labels[i] == r.labels[i % 3]);
        // Same seed, same result.
        CHECK(vigil::kmeans(data, 2, 3, o).labels == r.labels);
    }
}

TEST_CASE("k-means: the initial items are distinct data items", "[learn][kmeans]") {
    const auto data = three_blobs(10, 1.0);
    for (auto init : {vigil::kmeans_init::forgy, vigil::kmeans_init::plus_plus}) {
        const auto idx = vigil::kmeans_initial_indices(data, 2, 30, init, 3);
        REQUIRE(idx.size() == 30);
        std::vector<bool> seen(30, false);
        for (auto i : idx) {
            REQUIRE(i < 30);
            CHECK_FALSE(seen[i]);
            seen[i] = true;
        }
    }
}

TEST_CASE("k-means: same result as cv::kmeans from the same initial labels", "[learn][kmeans][opencv]") {
#if VIGIL_HAVE_OPENCV
    // Overlapping blobs need several iterations. Initial labels: item i -> i % 3 (all blobs mixed).
    for (double spread : {1.0, 1.6}) {
        const auto data = three_blobs(200, spread);
        const int n = static_cast<int>(data.size() / 2);
        std::vector<float> fdata(data.begin(), data.end());
        // The data as float, also for us, so both sides see identical numbers.
        std::vector<double> same(fdata.begin(), fdata.end());
        cv::Mat samples(n, 2, CV_32F, fdata.data());
        cv::Mat labels(n, 1, CV_32S);
        std::vector<int> initial(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) labels.at<int>(i) = initial[static_cast<std::size_t>(i)] = (i * 7 / 5) % 3;
        cv::Mat centres;
        cv::kmeans(samples, 3, labels, cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 0.0), 1,
                   cv::KMEANS_USE_INITIAL_LABELS, centres);

        const auto start = vigil::kmeans_update(same, 2, initial, std::vector<double>(6, 0.0));
        const auto r = vigil::kmeans(same, 2, start);
        REQUIRE(r.converged);
        INFO("spread " << spread << ", iterations " << r.iterations);
        CHECK(r.iterations > 3);
        int equal = 0;
        for (int i = 0; i < n; ++i) equal += r.labels[static_cast<std::size_t>(i)] == labels.at<int>(i);
        CHECK(equal == n);
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 2; ++j)
                CHECK(r.centres[static_cast<std::size_t>(k * 2 + j)] == Approx(centres.at<float>(k, j)).margin(1e-4));
    }
#else
    vigil_test::skipped("OpenCV not installed");
#endif
}

TEST_CASE("k-means: bad input gets a clear vigil::error", "[learn][kmeans]") {
    const std::vector<double> empty;
    CHECK_THROWS_WITH(vigil::kmeans(empty, 2, 1), Catch::Contains("no samples"));
    CHECK_THROWS_WITH(vigil::kmeans(table_4_1, 2, 5), Catch::Contains("k = 5") && Catch::Contains("4 samples"));
    CHECK_THROWS_WITH(vigil::kmeans(table_4_1, 2, 0), Catch::Contains("k = 0"));
    CHECK_THROWS_WITH(vigil::kmeans(table_4_1, 3, 1), Catch::Contains("not a multiple"));
    CHECK_THROWS_WITH(vigil::kmeans(table_4_1, 0, 1), Catch::Contains("dimension 0"));
    auto with_nan = table_4_1;
    with_nan[5] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(vigil::kmeans(with_nan, 2, 2), Catch::Contains("sample 2") && Catch::Contains("not finite"));
    with_nan[5] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(vigil::kmeans(with_nan, 2, 2), vigil::error);
    vigil::kmeans_options o;
    o.max_iterations = 0;
    CHECK_THROWS_WITH(vigil::kmeans(table_4_1, 2, 2, o), Catch::Contains("max_iterations"));
    CHECK_THROWS_WITH(vigil::kmeans_update(table_4_1, 2, std::vector<int>{0, 1, 2, 0}, std::vector<double>(4, 0.0)),
                      Catch::Contains("label 2"));
}

TEST_CASE("k-means: try_kmeans returns the errors kmeans throws, and the same clustering", "[learn][kmeans]") {
    const std::vector<double> empty;
    vigil_test::same_failure(vigil::try_kmeans(empty, 2, 1), [&] { return vigil::kmeans(empty, 2, 1); }, "no samples");
    vigil_test::same_failure(vigil::try_kmeans(table_4_1, 2, 5), [&] { return vigil::kmeans(table_4_1, 2, 5); },
                             "kmeans: k = 5 clusters requested for 4 samples");
    vigil_test::same_failure(vigil::try_kmeans(table_4_1, 2, 0), [&] { return vigil::kmeans(table_4_1, 2, 0); }, "k = 0");
    auto with_nan = table_4_1;
    with_nan[5] = std::numeric_limits<double>::quiet_NaN();
    vigil_test::same_failure(vigil::try_kmeans(with_nan, 2, 2), [&] { return vigil::kmeans(with_nan, 2, 2); },
                             "kmeans: value 1 of sample 2 is not finite");
    vigil::kmeans_options o;
    o.max_iterations = 0;
    const std::vector<double> centres{1, 1, 5, 7};
    vigil_test::same_failure(vigil::try_kmeans(table_4_1, 2, std::span<const double>(centres), o),
                             [&] { return vigil::kmeans(table_4_1, 2, std::span<const double>(centres), o); },
                             "max_iterations = 0");
    // Valid data: the plain form's clustering.
    const auto tried = vigil::try_kmeans(table_4_1, 2, std::span<const double>(centres));
    REQUIRE(tried);
    const auto plain = vigil::kmeans(table_4_1, 2, std::span<const double>(centres));
    CHECK(tried->labels == plain.labels);
    CHECK(tried->centres == plain.centres);
}

TEST_CASE("k-means: duplicate items and k = n give documented results", "[learn][kmeans]") {
    // k = n: every item is its own cluster, compactness 0 (Eq. 4.19).
    const auto r = vigil::kmeans(table_4_1, 2, 4);
    CHECK(r.compactness == 0.0);
    // Four identical items, k = 2: one mean gets every item (ties to the smaller index), the
    // other cluster is empty and keeps its initial mean, which is the same point.
    const std::vector<double> same = {3, 3, 3, 3, 3, 3, 3, 3};
    const auto s = vigil::kmeans(same, 2, 2);
    CHECK(s.labels == std::vector<int>{0, 0, 0, 0});
    CHECK(s.centres == std::vector<double>{3, 3, 3, 3});
    CHECK(s.converged);
}
