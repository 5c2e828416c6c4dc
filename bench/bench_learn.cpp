// bench_learn: the learn layer against OpenCV 4.6 on the same inputs.
//  1. HOG descriptor speed and identity vs cv::HOGDescriptor (64x128 windows from a KITTI frame).
//  2. k-means speed and identity vs cv::kmeans from the same initial labels.
//  3. HOG + linear SVM on the full GTI vehicle patch set (2826 cars, 3900 backgrounds):
//     accuracy of our SVM (and of cv::ml::SVM, linear, same C, when built with VIGIL_HAVE_OPENCV_ML).
//  4. (VIGIL_HAVE_OPENCV_ML, VIGIL_HAVE_EIGEN) GMM/EM vs cv::ml::EM from the same initial mixture.
// Usage: bench_learn [data folder]   (default: VIGIL_DATA or ../shared/data)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "vigil/learn/hog.hpp"
#include "vigil/learn/kmeans.hpp"
#include "vigil/learn/svm.hpp"
#if VIGIL_HAVE_EIGEN
#include "vigil/learn/gmm.hpp"
#endif

#if VIGIL_HAVE_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/objdetect.hpp>
#if VIGIL_HAVE_OPENCV_ML
#include <opencv2/ml.hpp>
#endif

namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;

template <class F>
double median_ms(F f, int repeats = 7) {
    std::vector<double> t;
    for (int i = 0; i < repeats; ++i) {
        const auto start = clock_type::now();
        f();
        t.push_back(std::chrono::duration<double, std::milli>(clock_type::now() - start).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

vigil::image_view<const vigil::gray8> view_of(const cv::Mat& m) {
    return {m.ptr<vigil::gray8>(), m.cols, m.rows, vigil::byte_stride(m.step)};
}

std::vector<fs::path> frames(const fs::path& folder) {
    std::vector<std::pair<long, fs::path>> v;
    for (const auto& e : fs::directory_iterator(folder)) {
        if (e.path().extension() != ".png") continue;
        const std::string s = e.path().stem().string();
        const auto digits = s.find_first_of("0123456789");
        v.emplace_back(digits == std::string::npos ? -1 : std::stol(s.substr(digits)), e.path());
    }
    std::sort(v.begin(), v.end());
    std::vector<fs::path> out;
    for (auto& [n, p] : v) out.push_back(p);
    return out;
}

void bench_hog(const fs::path& data) {
    const cv::Mat grey = cv::imread((data / "kitti_object_sample/image_2/000000.png").string(), cv::IMREAD_GRAYSCALE);
    if (grey.empty()) {
        std::printf("HOG: SKIPPED (no KITTI frame)\n");
        return;
    }
    std::vector<cv::Point> locations;
    for (int y = 0; y + 128 <= grey.rows; y += 16)
        for (int x = 0; x + 64 <= grey.cols; x += 16) locations.emplace_back(x, y);
    std::vector<cv::Mat> windows;
    for (const auto& p : locations) windows.push_back(grey(cv::Rect(p.x, p.y, 64, 128)).clone());
    for (bool gamma : {false, true}) {
        cv::HOGDescriptor theirs(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
        theirs.gammaCorrection = gamma;
        const vigil::hog ours(vigil::hog_parameters::opencv({64, 128}, gamma));
        std::vector<std::vector<float>> a(windows.size()), b(windows.size());
        const double t_cv = median_ms([&] {
            for (std::size_t i = 0; i < windows.size(); ++i) theirs.compute(windows[i], b[i]);
        });
        const double t_ours = median_ms([&] {
            for (std::size_t i = 0; i < windows.size(); ++i) a[i] = ours.compute(view_of(windows[i]));
        });
        std::size_t values = 0, within = 0;
        double max_diff = 0;
        for (std::size_t i = 0; i < windows.size(); ++i)
            for (std::size_t j = 0; j < a[i].size(); ++j) {
                const double d = std::abs(double(a[i][j]) - b[i][j]);
                max_diff = std::max(max_diff, d);
                within += d <= 1e-5;
                ++values;
            }
        std::printf("HOG 64x128 (gamma %s), %zu windows: ours %.2f ms, OpenCV %.2f ms, ratio ours/OpenCV %.2f; "
                    "%zu/%zu values within 1e-5, max |diff| %.3g\n",
                    gamma ? "on " : "off", windows.size(), t_ours, t_cv, t_ours / t_cv, within, values, max_diff);
    }
    const vigil::hog book(vigil::hog_parameters::book());
    std::vector<float> out;
    const double t_book = median_ms([&] {
        for (const auto& w : windows) out = book.compute(view_of(w));
    });
    std::printf("HOG 64x128 book preset (plain L2, no interpolation): %.2f ms for %zu windows\n", t_book, windows.size());
}

void bench_kmeans() {
    std::uint64_t state = 777;
    auto uniform = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
    };
    const int n = 20000, dim = 4, k = 8;
    std::vector<float> f;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < dim; ++j)
            f.push_back(static_cast<float>((i % k) * (j % 2 ? 1.0 : 0.7) + 1.5 * std::sqrt(-2 * std::log(uniform())) *
                                                                                std::cos(6.283185307179586 * uniform())));
    std::vector<double> d(f.begin(), f.end());
    std::vector<int> initial(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) initial[static_cast<std::size_t>(i)] = (i * 7 / 3) % k;
    cv::Mat labels, centres;
    const double t_cv = median_ms([&] {
        labels = cv::Mat(n, 1, CV_32S, initial.data()).clone();
        cv::kmeans(cv::Mat(n, dim, CV_32F, f.data()), k, labels,
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 0.0), 1,
                   cv::KMEANS_USE_INITIAL_LABELS, centres);
    }, 5);
    vigil::kmeans_result r;
    const double t_ours = median_ms([&] {
        const auto start = vigil::kmeans_update(d, dim, initial, std::vector<double>(k * dim, 0.0));
        r = vigil::kmeans(d, dim, start);
    }, 5);
    int same = 0;
    for (int i = 0; i < n; ++i) same += r.labels[static_cast<std::size_t>(i)] == labels.at<int>(i);
    double max_diff = 0;
    for (int i = 0; i < k * dim; ++i) max_diff = std::max(max_diff, std::abs(r.centres[static_cast<std::size_t>(i)] - centres.at<float>(i / dim, i % dim)));
    std::printf("k-means n=%d dim=%d k=%d (%d iterations): ours %.2f ms, cv::kmeans %.2f ms, ratio %.2f; "
                "labels identical %d/%d, max centre |diff| %.3g\n",
                n, dim, k, r.iterations, t_ours, t_cv, t_ours / t_cv, same, n, max_diff);
}

void bench_gti(const fs::path& data) {
    const fs::path root = data / "gti_vehicle_patches_64";
    if (!fs::is_directory(root)) {
        std::printf("GTI: SKIPPED (%s not found)\n", root.string().c_str());
        return;
    }
    const std::pair<const char*, int> folders[] = {{"vehicles/GTI_Far", 1}, {"vehicles/GTI_Left", 1},
                                                   {"vehicles/GTI_MiddleClose", 1}, {"vehicles/GTI_Right", 1},
                                                   {"non-vehicles/GTI", -1}};
    std::vector<cv::Mat> patches;
    std::vector<int> labels;
    std::vector<bool> is_test;
    for (const auto& [folder, label] : folders) {
        const auto files = frames(root / folder);
        for (std::size_t i = 0; i < files.size(); ++i) {
            patches.push_back(cv::imread(files[i].string(), cv::IMREAD_GRAYSCALE));
            labels.push_back(label);
            // Consecutive frames are near copies: split by runs of 50 frames, every 5th run is test.
            is_test.push_back((i / 50) % 5 == 4);
        }
    }
    std::printf("GTI: %zu patches (split: runs of 50 consecutive frames per folder, every 5th run tested)\n",
                patches.size());
    for (const char* preset : {"book", "opencv"}) {
        const vigil::hog hog(std::string(preset) == "book" ? vigil::hog_parameters::book({64, 64})
                                                           : vigil::hog_parameters::opencv({64, 64}));
        const std::size_t dim = hog.descriptor_size();
        std::vector<float> train, test;
        std::vector<int> train_y, test_y;
        for (std::size_t i = 0; i < patches.size(); ++i) {
            const auto d = hog.compute(view_of(patches[i]));
            auto& x = is_test[i] ? test : train;
            x.insert(x.end(), d.begin(), d.end());
            (is_test[i] ? test_y : train_y).push_back(labels[i]);
        }
        for (double lambda : {1e-3, 1e-4}) {
            vigil::svm_options o;
            o.lambda = lambda;
            vigil::linear_svm svm;
            const double t_train = median_ms([&] { svm = vigil::train_linear_svm(train, dim, train_y, o); }, 1);
            std::size_t correct = 0, tp = 0, positives = 0;
            for (std::size_t i = 0; i < test_y.size(); ++i) {
                const int p = svm.predict(std::span<const float>(&test[i * dim], dim));
                correct += p == test_y[i];
                positives += test_y[i] == 1;
                tp += p == 1 && test_y[i] == 1;
            }
            std::printf("  HOG %-6s + our linear SVM (lambda %.0e, C %.3g): train %zu, test %zu, accuracy %.4f "
                        "(cars found %.4f), %d passes, %s, %.0f ms\n",
                        preset, lambda, 1 / (2 * lambda * static_cast<double>(train_y.size())), train_y.size(),
                        test_y.size(), static_cast<double>(correct) / static_cast<double>(test_y.size()),
                        static_cast<double>(tp) / static_cast<double>(positives), svm.passes,
                        svm.converged ? "converged" : "NOT converged", t_train);
#if VIGIL_HAVE_OPENCV_ML
            auto cv_svm = cv::ml::SVM::create();
            cv_svm->setType(cv::ml::SVM::C_SVC);
            cv_svm->setKernel(cv::ml::SVM::LINEAR);
            cv_svm->setC(1 / (2 * lambda * static_cast<double>(train_y.size())));
            cv_svm->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-3));
            const cv::Mat X(static_cast<int>(train_y.size()), static_cast<int>(dim), CV_32F, train.data());
            const cv::Mat Y(static_cast<int>(train_y.size()), 1, CV_32S, train_y.data());
            const double t_cv = median_ms([&] { cv_svm->train(X, cv::ml::ROW_SAMPLE, Y); }, 1);
            const cv::Mat T(static_cast<int>(test_y.size()), static_cast<int>(dim), CV_32F, test.data());
            cv::Mat predicted;
            cv_svm->predict(T, predicted);
            std::size_t cv_correct = 0, agree = 0;
            for (std::size_t i = 0; i < test_y.size(); ++i) {
                const int p = predicted.at<float>(static_cast<int>(i)) > 0 ? 1 : -1;
                cv_correct += p == test_y[i];
                agree += p == svm.predict(std::span<const float>(&test[i * dim], dim));
            }
            std::printf("  HOG %-6s + cv::ml::SVM linear (same C): accuracy %.4f, %.0f ms; predictions agree with "
                        "ours on %zu/%zu\n",
                        preset, static_cast<double>(cv_correct) / static_cast<double>(test_y.size()), t_cv, agree,
                        test_y.size());
#endif
        }
    }
#if !VIGIL_HAVE_OPENCV_ML
    std::printf("  cv::ml::SVM comparison: SKIPPED (built without OpenCV's ml module, VIGIL_HAVE_OPENCV_ML)\n");
#endif
}

#if VIGIL_HAVE_OPENCV_ML && VIGIL_HAVE_EIGEN
void bench_gmm() {
    // 3 components in 2D, 6000 samples (fixed seed), both EMs from the same k-means start.
    std::uint64_t state = 2024;
    auto uniform = [&] {
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
    };
    auto normal = [&] { return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); };
    const int N = 6000;
    Eigen::MatrixXd X(N, 2);
    for (int n = 0; n < N; ++n) {
        const double u = uniform();
        const double a = normal(), b = normal();
        if (u < 0.5) X.row(n) << a, 0.3 * a + 0.64 * b;
        else if (u < 0.8) X.row(n) << 5 + 0.77 * a, 1 - 0.26 * a + 0.86 * b;
        else X.row(n) << 1 + 0.63 * a, 6 + 1.22 * b;
    }
    vigil::gmm_options o;
    o.max_iterations = 1;
    const auto start = vigil::fit_gmm(X, 3, o);  // k-means start + one EM step
    vigil::gaussian_mixture initial(start.components());
    // The same budget for both: 30 iterations (ours stops earlier only if Eq. 4.54 stops changing
    // exactly; OpenCV with COUNT only and epsilon 0 runs all 30).
    o.max_iterations = 30;
    o.tolerance = 0;
    o.regularisation = 0;
    vigil::gaussian_mixture ours;
    const double t_ours = median_ms([&] { ours = vigil::fit_gmm(X, initial, o); }, 3);

    cv::Mat samples(N, 2, CV_64F), means0(3, 2, CV_64F), weights0(1, 3, CV_64F);
    for (int n = 0; n < N; ++n) samples.at<double>(n, 0) = X(n, 0), samples.at<double>(n, 1) = X(n, 1);
    std::vector<cv::Mat> covs0;
    for (int k = 0; k < 3; ++k) {
        const auto& c = initial.components()[static_cast<std::size_t>(k)];
        means0.at<double>(k, 0) = c.mean[0], means0.at<double>(k, 1) = c.mean[1];
        weights0.at<double>(0, k) = c.weight;
        cv::Mat cov(2, 2, CV_64F);
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) cov.at<double>(i, j) = c.covariance(i, j);
        covs0.push_back(cov);
    }
    cv::Ptr<cv::ml::EM> em;
    const double t_cv = median_ms([&] {
        em = cv::ml::EM::create();
        em->setClustersNumber(3);
        em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
        em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, 30, 0.0));
        em->trainE(samples, means0, covs0, weights0);
    }, 3);
    const cv::Mat means = em->getMeans(), weights = em->getWeights();
    std::vector<cv::Mat> covs;
    em->getCovs(covs);
    double dm = 0, dc = 0, dw = 0;
    for (int k = 0; k < 3; ++k) {
        const auto& c = ours.components()[static_cast<std::size_t>(k)];
        dw = std::max(dw, std::abs(c.weight - weights.at<double>(0, k)));
        for (int i = 0; i < 2; ++i) {
            dm = std::max(dm, std::abs(c.mean[i] - means.at<double>(k, i)));
            for (int j = 0; j < 2; ++j) dc = std::max(dc, std::abs(c.covariance(i, j) - covs[static_cast<std::size_t>(k)].at<double>(i, j)));
        }
    }
    std::printf("GMM/EM 6000 x 2, K = 3, same start: ours %d iterations %.1f ms, cv::ml::EM (30 iterations) %.1f ms, ratio %.2f; "
                "max |diff| weights %.2g, means %.2g, covariances %.2g\n",
                ours.iterations, t_ours, t_cv, t_ours / t_cv, dw, dm, dc);
}
#endif

}  // namespace

int main(int argc, char** argv) {
    cv::setNumThreads(1);
    const char* env = std::getenv("VIGIL_DATA");
    const fs::path data = argc > 1 ? fs::path(argv[1]) : env && *env ? fs::path(env) : fs::path(VIGIL_DATA_DEFAULT);
    bench_hog(data);
    bench_kmeans();
    bench_gti(data);
#if VIGIL_HAVE_OPENCV_ML && VIGIL_HAVE_EIGEN
    bench_gmm();
#endif
}

#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
}
#endif
