// The benchmark harness every bench/ program uses, so that every speed figure vigil quotes is
// measured the same way (DEVELOPERS.md, "Speed is measured, not claimed"):
//
// - the peer (OpenCV, fuzzylite) and vigil run in the same process on the same input, and their
//   outputs are compared (a faster wrong answer is caught);
// - time is the thread's CPU time (CLOCK_THREAD_CPUTIME_ID), with the wall clock beside it: on a
//   shared, noisy machine the wall clock charges one side for the other programs' time;
// - peer and vigil run in interleaved batches of (about) equal duration, each batch many calls,
//   and the figure is the median over the batches of the per-batch ratio peer / vigil, with its
//   minimum and maximum: batches of unequal length would flatter whichever side runs shorter;
// - `--fresh` also times one call in a fresh process per contender, alternating, as a user's
//   program that runs once pays it (cold caches, page faults of first-touched buffers).
//
// A bench registers cases; each case is built only when it runs (so `--case` and the fresh child
// processes build just one):
//
//   vigil_bench::harness h(argc, argv, "bench_cascade: vigil::detect vs cv::CascadeClassifier");
//   h.add("face default VGA", [&] {
//       vigil_bench::bench_case c;
//       c.peer = {"OpenCV", [&] { cv_detect(); }};
//       c.ours = {{"1 thread", [&] { vigil_detect(); }}};
//       c.outputs = [&] { return same_boxes() ? std::string("identical") : "DIFFERENT"; };
//       return c;
//   });
//   return h.finish();
//
// Options: --batch-seconds S (0.25), --batches N (9), --case SUBSTRING (run the matching cases),
// --fresh (add the fresh-process column), --fresh-runs N (7), --list.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

namespace vigil_bench {

/// CPU time of the calling thread, in seconds.
inline double thread_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
/// Monotonic wall-clock time, in seconds.
inline double wall_seconds() {
    timespec t{};
    clock_gettime(CLOCK_MONOTONIC, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The median of `v` (the mean of the two middle values for an even count); 0 for none.
inline double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

/// The outputs column for values compared numerically: "<what>max |diff| 3e-16", marked
/// "DIFFERENT: " (which fails the bench) when the difference exceeds `tolerance`.
inline std::string max_difference(double diff, double tolerance, const char* what = "") {
    char text[96];
    std::snprintf(text, sizeof text, "%s%smax |diff| %.0e", diff > tolerance || diff != diff ? "DIFFERENT: " : "", what, diff);
    return text;
}

/// A contender: its name and one unit of its work (e.g. one detect call on the case's image).
struct contender {
    std::string name;
    std::function<void()> run;
};

/// A case: the peer, one or more vigil variants on the same input, and the comparison of their
/// outputs after they ran ("identical", "max |diff| 3e-16", or anything starting with
/// "DIFFERENT", which makes the bench fail). Without a peer (not installed), `peer.run` is empty
/// and only vigil's times are shown.
struct bench_case {
    contender peer;
    std::vector<contender> ours;
    std::function<std::string()> outputs;
    std::string note;  // printed after the case's lines (sizes, counts)
};

/// Per-unit times of one contender over the batches, and its ratios to the peer.
struct timing {
    std::vector<double> cpu, wall;  // seconds per unit, one entry per batch
    std::vector<double> ratio_cpu, ratio_wall;
};

class harness {
public:
    harness(int argc, char** argv, std::string title) : title_(std::move(title)) {
        self_ = argc > 0 ? argv[0] : "";
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            const auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
            if (a == "--batch-seconds") batch_seconds_ = std::atof(next().c_str());
            else if (a == "--batches") batches_ = std::max(1, std::atoi(next().c_str()));
            else if (a == "--case") filter_ = next();
            else if (a == "--fresh") fresh_ = true;
            else if (a == "--fresh-runs") fresh_runs_ = std::max(1, std::atoi(next().c_str()));
            else if (a == "--list") list_ = true;
            else if (a == "--fresh-child") child_case_ = next(), child_contender_ = std::atoi(next().c_str());
            else args_.push_back(a);
        }
        if (child_case_.empty() && !list_) {
            std::printf("%s\n", title_.c_str());
            std::printf("thread CPU time per call, median over %d interleaved batches of ~%.2f s each; ratio = peer / vigil "
                        "per batch, median [min, max]%s\n",
                        batches_, batch_seconds_, fresh_ ? "; fresh: one call per new process, median of the runs" : "");
            std::printf("%-34s %-16s %11s %11s  %-22s %7s %s%s\n", "case", "vigil", "peer us", "vigil us", "ratio [min, max]",
                        "wall", fresh_ ? "  fresh   " : "", "outputs");
        }
    }

    /// Arguments the harness did not consume, in order (a bench's own, e.g. an image path).
    [[nodiscard]] const std::vector<std::string>& arguments() const noexcept { return args_; }

    /// Registers a case and runs it unless filtered out; `build` sets it up (loads, decodes).
    void add(const std::string& name, const std::function<bench_case()>& build) {
        if (list_) {
            std::printf("%s\n", name.c_str());
            return;
        }
        if (!child_case_.empty()) {
            if (name == child_case_) run_child(build());
            return;
        }
        if (!filter_.empty() && name.find(filter_) == std::string::npos) return;
        run_case(name, build());
    }

    /// Prints the summary; the exit code: 1 when any case's outputs differed.
    int finish() {
        if (!child_case_.empty() || list_) return 0;
        std::printf("%s\n", failed_ ? "OUTPUTS DIFFER" : "all outputs agree");
        return failed_ ? 1 : 0;
    }

private:
    // Runs `f` n times; returns {cpu, wall} seconds per call.
    static std::pair<double, double> batch(const std::function<void()>& f, long n) {
        const double c0 = thread_seconds(), w0 = wall_seconds();
        for (long i = 0; i < n; ++i) f();
        return {(thread_seconds() - c0) / static_cast<double>(n), (wall_seconds() - w0) / static_cast<double>(n)};
    }
    // Calls per batch so that a batch lasts about batch_seconds_ of CPU time.
    long calls_per_batch(const std::function<void()>& f) const {
        f();  // warm-up: first-touch costs belong to --fresh
        long n = 1;
        for (;;) {
            const double t = batch(f, n).first * static_cast<double>(n);
            if (t >= batch_seconds_ / 4 || n >= (1L << 30)) {
                const double per_call = std::max(t / static_cast<double>(n), 1e-9);
                return std::max(1L, static_cast<long>(batch_seconds_ / per_call));
            }
            n *= 4;
        }
    }

    void run_case(const std::string& name, bench_case c) {
        const bool has_peer = static_cast<bool>(c.peer.run);
        std::vector<const contender*> all;
        if (has_peer) all.push_back(&c.peer);
        for (const auto& o : c.ours) all.push_back(&o);
        std::vector<long> calls;
        for (const contender* k : all) calls.push_back(calls_per_batch(k->run));
        std::vector<timing> t(all.size());
        for (int b = 0; b < batches_; ++b) {
            // Interleaved, the order rotating from batch to batch so no contender always goes first.
            for (std::size_t j = 0; j < all.size(); ++j) {
                const std::size_t k = (j + static_cast<std::size_t>(b)) % all.size();
                const auto [cpu, wall] = batch(all[k]->run, calls[k]);
                t[k].cpu.push_back(cpu);
                t[k].wall.push_back(wall);
            }
            if (has_peer)
                for (std::size_t k = 1; k < all.size(); ++k) {
                    t[k].ratio_cpu.push_back(t[0].cpu.back() / t[k].cpu.back());
                    t[k].ratio_wall.push_back(t[0].wall.back() / t[k].wall.back());
                }
        }
        const std::string outputs = c.outputs ? c.outputs() : std::string("-");
        if (outputs.rfind("DIFFERENT", 0) == 0) failed_ = true;
        for (std::size_t i = 0; i < c.ours.size(); ++i) {
            const timing& ti = t[has_peer ? i + 1 : i];
            char ratio[64] = "-", wall[16] = "-", fresh[32] = "";
            if (has_peer) {
                std::snprintf(ratio, sizeof ratio, "%6.2fx [%.2f, %.2f]", median(ti.ratio_cpu),
                              *std::min_element(ti.ratio_cpu.begin(), ti.ratio_cpu.end()),
                              *std::max_element(ti.ratio_cpu.begin(), ti.ratio_cpu.end()));
                std::snprintf(wall, sizeof wall, "%6.2fx", median(ti.ratio_wall));
            }
            if (fresh_) {
                if (has_peer) std::snprintf(fresh, sizeof fresh, "%7.2fx  ", fresh_ratio(name, static_cast<int>(i) + 1));
                else std::snprintf(fresh, sizeof fresh, "%9s ", "-");
            }
            std::printf("%-34s %-16s %11.3f %11.3f  %-22s %7s %s%s\n", i == 0 ? name.c_str() : "", c.ours[i].name.c_str(),
                        has_peer ? 1e6 * median(t[0].cpu) : 0.0, 1e6 * median(ti.cpu), ratio, wall, fresh,
                        i == 0 ? outputs.c_str() : "");
        }
        if (!c.note.empty()) std::printf("%-34s %s\n", "", c.note.c_str());
        std::fflush(stdout);
    }

    // In a fresh process: build the case, time one call of contender `child_contender_` (0 = the
    // peer), print the seconds.
    void run_child(bench_case c) const {
        const contender& k = child_contender_ == 0 ? c.peer : c.ours.at(static_cast<std::size_t>(child_contender_ - 1));
        const double c0 = thread_seconds();
        k.run();
        std::printf("vigil-bench-fresh %.9f\n", thread_seconds() - c0);
    }
    double fresh_seconds(const std::string& name, int contender_index) const {
        std::string cmd = "'" + self_ + "' --fresh-child '" + name + "' " + std::to_string(contender_index);
        for (const auto& a : args_) cmd += " '" + a + "'";
        FILE* p = popen(cmd.c_str(), "r");
        if (!p) return 0;
        char line[256];
        double s = 0;
        while (std::fgets(line, sizeof line, p))
            if (std::sscanf(line, "vigil-bench-fresh %lf", &s) == 1) break;
        pclose(p);
        return s;
    }
    // Median over fresh_runs_ alternating pairs of processes of peer / vigil.
    double fresh_ratio(const std::string& name, int contender_index) const {
        std::vector<double> r;
        for (int i = 0; i < fresh_runs_; ++i) {
            const double peer = fresh_seconds(name, 0), ours = fresh_seconds(name, contender_index);
            if (ours > 0) r.push_back(peer / ours);
        }
        return median(r);
    }

    std::string title_, self_, filter_, child_case_;
    std::vector<std::string> args_;
    double batch_seconds_ = 0.25;
    int batches_ = 9, fresh_runs_ = 7, child_contender_ = 0;
    bool fresh_ = false, list_ = false, failed_ = false;
};

}  // namespace vigil_bench
