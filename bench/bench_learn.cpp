// bench_learn: the learn layer against OpenCV 4.6 (cv::setNumThreads(1)) on the same inputs,
// through the bench harness (bench/harness.hpp: thread CPU time, interleaved batches of equal
// length, median [min, max] of the per-batch ratios OpenCV / vigil, outputs compared):
//   HOG 64x128, opencv() preset vs cv::HOGDescriptor::compute, gamma off / on: a unit is the 1,168
//     windows of a KITTI frame (every 16 pixels), vigil with a fresh workspace per call (compute(view))
//     and with one reused hog_workspace; outputs: max |diff| of every value (DIFFERENT above 1e-5)
//   HOG book() preset (no peer: OpenCV has no plain-L2, no-interpolation HOG)
//   k-means 20,000 x 4, k = 8, from the same initial labels as cv::kmeans: labels and centres
//   GMM/EM 6,000 x 2, K = 3, from the same initial mixture as cv::ml::EM (VIGIL_HAVE_EIGEN)
// then, not timed by the harness (cv::ml::SVM trains for seconds): HOG + linear SVM on the GTI
// vehicle patches, accuracy of ours and of cv::ml::SVM (linear, same C), once.
// Usage: bench_learn [harness options: --batches N --batch-seconds S --case NAME --fresh] [data folder]
// (data: VIGIL_DATA or ../shared/data).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <memory>
#include <vector>

#include "harness.hpp"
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
/// Thread CPU milliseconds of one call of `f` (the GTI training, too long for the harness's batches).
template <class F>
double cpu_ms(F f) {
    const double t0 = vigil_bench::thread_seconds();
    f();
    return 1e3 * (vigil_bench::thread_seconds() - t0);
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

/// The windows of a KITTI frame, every 16 pixels, as OpenCV computes them and as views for vigil.
struct hog_input {
    cv::Mat grey;
    std::vector<cv::Mat> windows;
};

void add_hog_cases(vigil_bench::harness& h, const std::shared_ptr<hog_input>& in) {
    for (const bool gamma : {false, true}) {
        h.add(std::string("HOG 64x128 opencv(), gamma ") + (gamma ? "on" : "off"), [in, gamma] {
            auto theirs = std::make_shared<cv::HOGDescriptor>(cv::Size(64, 128), cv::Size(16, 16), cv::Size(8, 8),
                                                              cv::Size(8, 8), 9);
            theirs->gammaCorrection = gamma;
            auto ours = std::make_shared<vigil::hog>(vigil::hog_parameters::opencv({64, 128}, gamma));
            const std::size_t n = in->windows.size();
            auto cv_out = std::make_shared<std::vector<std::vector<float>>>(n);
            auto plain = std::make_shared<std::vector<std::vector<float>>>(n);
            auto reused = std::make_shared<std::vector<std::vector<float>>>(n);
            auto workspace = std::make_shared<vigil::hog_workspace>();
            vigil_bench::bench_case c;
            c.peer = {"OpenCV", [in, theirs, cv_out] {
                          for (std::size_t i = 0; i < in->windows.size(); ++i) theirs->compute(in->windows[i], (*cv_out)[i]);
                      }};
            c.ours = {{"compute(view)", [in, ours, plain] {
                           for (std::size_t i = 0; i < in->windows.size(); ++i) (*plain)[i] = ours->compute(view_of(in->windows[i]));
                       }},
                      {"with workspace", [in, ours, reused, workspace] {
                           for (std::size_t i = 0; i < in->windows.size(); ++i)
                               ours->compute(view_of(in->windows[i]), (*reused)[i], *workspace);
                       }}};
            c.outputs = [cv_out, plain, reused] {
                double diff = 0;
                for (std::size_t i = 0; i < cv_out->size(); ++i) {
                    if ((*plain)[i].size() != (*cv_out)[i].size() || (*reused)[i] != (*plain)[i]) return std::string("DIFFERENT sizes or variants");
                    for (std::size_t j = 0; j < (*cv_out)[i].size(); ++j)
                        diff = std::max(diff, std::abs(double((*plain)[i][j]) - (*cv_out)[i][j]));
                }
                return vigil_bench::max_difference(diff, 1e-5);
            };
            c.note = std::to_string(n) + " windows, " + std::to_string(n * ours->descriptor_size()) + " values";
            return c;
        });
    }
    h.add("HOG 64x128 book() (no peer)", [in] {
        auto book = std::make_shared<vigil::hog>(vigil::hog_parameters::book());
        auto out = std::make_shared<std::vector<float>>();
        auto workspace = std::make_shared<vigil::hog_workspace>();
        vigil_bench::bench_case c;
        c.ours = {{"compute(view)", [in, book, out] {
                       for (const auto& w : in->windows) *out = book->compute(view_of(w));
                   }},
                  {"with workspace", [in, book, out, workspace] {
                       for (const auto& w : in->windows) book->compute(view_of(w), *out, *workspace);
                   }}};
        return c;
    });
}

void add_kmeans_case(vigil_bench::harness& h) {
    h.add("k-means 20000x4 k=8, same start", [] {
        struct input {
            int n = 20000, dim = 4, k = 8;
            std::vector<float> f;
            std::vector<double> d;
            std::vector<int> initial;
            cv::Mat labels, centres;
            vigil::kmeans_result r;
        };
        auto in = std::make_shared<input>();
        std::uint64_t state = 777;
        auto uniform = [&] {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
        };
        for (int i = 0; i < in->n; ++i)
            for (int j = 0; j < in->dim; ++j)
                in->f.push_back(static_cast<float>((i % in->k) * (j % 2 ? 1.0 : 0.7) +
                                                   1.5 * std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform())));
        in->d.assign(in->f.begin(), in->f.end());
        in->initial.resize(static_cast<std::size_t>(in->n));
        for (int i = 0; i < in->n; ++i) in->initial[static_cast<std::size_t>(i)] = (i * 7 / 3) % in->k;
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [in] {
                      in->labels = cv::Mat(in->n, 1, CV_32S, in->initial.data()).clone();
                      cv::kmeans(cv::Mat(in->n, in->dim, CV_32F, in->f.data()), in->k, in->labels,
                                 cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 0.0), 1,
                                 cv::KMEANS_USE_INITIAL_LABELS, in->centres);
                  }};
        c.ours = {{"kmeans", [in] {
                       const auto start = vigil::kmeans_update(in->d, static_cast<std::size_t>(in->dim), in->initial,
                                                               std::vector<double>(static_cast<std::size_t>(in->k * in->dim), 0.0));
                       in->r = vigil::kmeans(in->d, static_cast<std::size_t>(in->dim), start);
                   }}};
        c.outputs = [in] {
            int same = 0;
            for (int i = 0; i < in->n; ++i) same += in->r.labels[static_cast<std::size_t>(i)] == in->labels.at<int>(i);
            double diff = 0;
            for (int i = 0; i < in->k * in->dim; ++i)
                diff = std::max(diff, std::abs(in->r.centres[static_cast<std::size_t>(i)] - in->centres.at<float>(i / in->dim, i % in->dim)));
            if (same != in->n) return "DIFFERENT labels: " + std::to_string(in->n - same) + " of " + std::to_string(in->n);
            return "labels identical, centres " + vigil_bench::max_difference(diff, 1e-4) + " (" +
                   std::to_string(in->r.iterations) + " iterations)";
        };
        return c;
    });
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
            const double t_train = cpu_ms([&] { svm = vigil::train_linear_svm(train, dim, train_y, o); });
            std::size_t correct = 0, tp = 0, positives = 0;
            for (std::size_t i = 0; i < test_y.size(); ++i) {
                const int p = svm.predict(std::span<const float>(&test[i * dim], dim));
                correct += p == test_y[i];
                positives += test_y[i] == 1;
                tp += p == 1 && test_y[i] == 1;
            }
            std::printf("  HOG %-6s + our linear SVM (lambda %.0e, C %.3g): train %zu, test %zu, accuracy %.4f "
                        "(cars found %.4f), %d passes, %s, %.0f ms CPU\n",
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
            const double t_cv = cpu_ms([&] { cv_svm->train(X, cv::ml::ROW_SAMPLE, Y); });
            const cv::Mat T(static_cast<int>(test_y.size()), static_cast<int>(dim), CV_32F, test.data());
            cv::Mat predicted;
            cv_svm->predict(T, predicted);
            std::size_t cv_correct = 0, agree = 0;
            for (std::size_t i = 0; i < test_y.size(); ++i) {
                const int p = predicted.at<float>(static_cast<int>(i)) > 0 ? 1 : -1;
                cv_correct += p == test_y[i];
                agree += p == svm.predict(std::span<const float>(&test[i * dim], dim));
            }
            std::printf("  HOG %-6s + cv::ml::SVM linear (same C): accuracy %.4f, %.0f ms CPU; predictions agree with "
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
void add_gmm_case(vigil_bench::harness& h) {
    h.add("GMM/EM 6000x2 K=3, same start", [] {
        // 3 components in 2D, 6000 samples (fixed seed), both EMs from the same k-means start.
        struct input {
            Eigen::MatrixXd X;
            vigil::gaussian_mixture initial, ours;
            vigil::gmm_options o;
            cv::Mat samples, means0, weights0;
            std::vector<cv::Mat> covs0;
            cv::Ptr<cv::ml::EM> em;
        };
        auto in = std::make_shared<input>();
        std::uint64_t state = 2024;
        auto uniform = [&] {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
        };
        auto normal = [&] { return std::sqrt(-2 * std::log(uniform())) * std::cos(6.283185307179586 * uniform()); };
        const int N = 6000;
        in->X.resize(N, 2);
        for (int n = 0; n < N; ++n) {
            const double u = uniform();
            const double a = normal(), b = normal();
            if (u < 0.5) in->X.row(n) << a, 0.3 * a + 0.64 * b;
            else if (u < 0.8) in->X.row(n) << 5 + 0.77 * a, 1 - 0.26 * a + 0.86 * b;
            else in->X.row(n) << 1 + 0.63 * a, 6 + 1.22 * b;
        }
        in->o.max_iterations = 1;
        in->initial = vigil::gaussian_mixture(vigil::fit_gmm(in->X, 3, in->o).components());  // k-means + one EM step
        // The same budget for both: 30 iterations (ours stops earlier only if Eq. 4.54 stops
        // changing exactly; OpenCV with COUNT only and epsilon 0 runs all 30).
        in->o.max_iterations = 30;
        in->o.tolerance = 0;
        in->o.regularisation = 0;
        in->samples = cv::Mat(N, 2, CV_64F);
        in->means0 = cv::Mat(3, 2, CV_64F);
        in->weights0 = cv::Mat(1, 3, CV_64F);
        for (int n = 0; n < N; ++n) in->samples.at<double>(n, 0) = in->X(n, 0), in->samples.at<double>(n, 1) = in->X(n, 1);
        for (int k = 0; k < 3; ++k) {
            const auto& c = in->initial.components()[static_cast<std::size_t>(k)];
            in->means0.at<double>(k, 0) = c.mean[0], in->means0.at<double>(k, 1) = c.mean[1];
            in->weights0.at<double>(0, k) = c.weight;
            cv::Mat cov(2, 2, CV_64F);
            for (int i = 0; i < 2; ++i)
                for (int j = 0; j < 2; ++j) cov.at<double>(i, j) = c.covariance(i, j);
            in->covs0.push_back(cov);
        }
        vigil_bench::bench_case c;
        c.peer = {"OpenCV", [in] {
                      in->em = cv::ml::EM::create();
                      in->em->setClustersNumber(3);
                      in->em->setCovarianceMatrixType(cv::ml::EM::COV_MAT_GENERIC);
                      in->em->setTermCriteria(cv::TermCriteria(cv::TermCriteria::COUNT, 30, 0.0));
                      in->em->trainE(in->samples, in->means0, in->covs0, in->weights0);
                  }};
        c.ours = {{"fit_gmm", [in] { in->ours = vigil::fit_gmm(in->X, in->initial, in->o); }}};
        c.outputs = [in] {
            const cv::Mat means = in->em->getMeans(), weights = in->em->getWeights();
            std::vector<cv::Mat> covs;
            in->em->getCovs(covs);
            double diff = 0;
            for (int k = 0; k < 3; ++k) {
                const auto& g = in->ours.components()[static_cast<std::size_t>(k)];
                diff = std::max(diff, std::abs(g.weight - weights.at<double>(0, k)));
                for (int i = 0; i < 2; ++i) {
                    diff = std::max(diff, std::abs(g.mean[i] - means.at<double>(k, i)));
                    for (int j = 0; j < 2; ++j)
                        diff = std::max(diff, std::abs(g.covariance(i, j) - covs[static_cast<std::size_t>(k)].at<double>(i, j)));
                }
            }
            return vigil_bench::max_difference(diff, 1e-9, "weights, means, covariances ") + " (ours " +
                   std::to_string(in->ours.iterations) + " iterations, OpenCV 30)";
        };
        return c;
    });
}
#endif

}  // namespace

int main(int argc, char** argv) {
    vigil_bench::harness h(argc, argv, std::string("bench_learn: HOG, k-means, GMM vs OpenCV ") + CV_VERSION + ", 1 thread");
    cv::setNumThreads(1);
    fs::path data;
    if (!h.arguments().empty()) data = h.arguments().front();
    if (data.empty()) {
        const char* env = std::getenv("VIGIL_DATA");
        data = env && *env ? fs::path(env) : fs::path(VIGIL_DATA_DEFAULT);
    }
    // The harness's own modes (a --fresh child, --list) and --case: the GTI accuracy runs only in a
    // full run or when --case names it.
    bool accuracy = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--fresh-child" || a == "--list") accuracy = false;
        if (a == "--case" && i + 1 < argc) accuracy = std::string("GTI accuracy").find(argv[i + 1]) != std::string::npos;
    }
    auto hog_in = std::make_shared<hog_input>();
    hog_in->grey = cv::imread((data / "kitti_object_sample/image_2/000000.png").string(), cv::IMREAD_GRAYSCALE);
    if (hog_in->grey.empty()) {
        std::printf("HOG: SKIPPED (no KITTI frame under %s)\n", data.string().c_str());
    } else {
        for (int y = 0; y + 128 <= hog_in->grey.rows; y += 16)
            for (int x = 0; x + 64 <= hog_in->grey.cols; x += 16) hog_in->windows.push_back(hog_in->grey(cv::Rect(x, y, 64, 128)).clone());
        add_hog_cases(h, hog_in);
    }
    add_kmeans_case(h);
#if VIGIL_HAVE_OPENCV_ML && VIGIL_HAVE_EIGEN
    add_gmm_case(h);
#endif
    const int status = h.finish();
    if (accuracy) bench_gti(data);
    return status;
}

#else
int main() {
    std::printf("SKIPPED: OpenCV not installed\n");
}
#endif
