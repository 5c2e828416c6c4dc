// Speed of vigil's fuzzy engines against fuzzylite 6, same rule base, same inputs, one process
// (bench/harness.hpp): the 45-rule 3-input engine of Sect. 8.6 and the 63-rule 8-input engine,
// centroid at resolution 100 and 1000. vigil's compile-time engine (static_engine) and its run-time
// engine loaded from the FLL text are each timed against fuzzylite's fl::Engine loaded from the
// same text; a unit is 1000 evaluations; outputs are compared (max |difference|).
//
//   bench_fuzzy [harness options: --batches N --batch-seconds S --case TEXT --fresh]
//   bench_fuzzy --instructions fuzzylite|static|runtime COUNT [--resolution R] [--eight]
//
// The second form runs COUNT evaluations of one contender on the 45-rule (or, with --eight, the
// 63-rule) case and exits, for instruction counts that do not depend on the machine's load:
//   valgrind --tool=callgrind --callgrind-out-file=/dev/null bench_fuzzy --instructions static 0
//   valgrind --tool=callgrind --callgrind-out-file=/dev/null bench_fuzzy --instructions static 10000
// (the difference of the two "Collected" counts / 10000 is the cost of one evaluation).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>
#include <vigil/fusion/fuzzy/collision_risk.hpp>
#include <vigil/fusion/fuzzy/fll.hpp>
#include <vigil/fusion/fuzzy/to_engine.hpp>

#include "harness.hpp"

#if VIGIL_HAVE_FUZZYLITE
#include <fl/Headers.h>
#endif

namespace fz = vigil::fuzzy;
namespace cr = vigil::fuzzy::collision_risk;

namespace {

/// The state of one case: the three engines and their outputs, kept alive while the harness runs.
template <std::size_t N, class StaticEngine>
struct fuzzy_case {
    StaticEngine static_engine;
    std::vector<std::array<double, N>> inputs;
    std::string fll;
    fz::runtime_engine loaded;
    fz::runtime_engine::workspace ws;
    std::vector<double> out_static, out_runtime, out_peer;
#if VIGIL_HAVE_FUZZYLITE
    std::unique_ptr<fl::Engine> peer;
#endif

    fuzzy_case(const StaticEngine& e, std::vector<std::array<double, N>> in, bool singletons, const char* label)
        : static_engine(e), inputs(std::move(in)), fll(fz::to_fll(fz::to_engine(e, label), singletons)),
          loaded(fz::parse_fll(fll, label)), out_static(inputs.size()), out_runtime(inputs.size()), out_peer(inputs.size()) {
#if VIGIL_HAVE_FUZZYLITE
        peer.reset(fl::FllImporter().fromString(fll));
#endif
    }

    /// Runs `count` evaluations of one contender (cycling through the inputs); returns a checksum.
    double run_instructions(const std::string& who, long count) {
        double sum = 0;
        std::array<double, 1> v{};
        for (long k = 0; k < count; ++k) {
            const auto& in = inputs[static_cast<std::size_t>(k) % inputs.size()];
            if (who == "static") {
                sum += static_engine.evaluate(in)[0];
            } else if (who == "runtime") {
                loaded.evaluate(in, v, ws);
                sum += v[0];
#if VIGIL_HAVE_FUZZYLITE
            } else if (who == "fuzzylite") {
                for (std::size_t i = 0; i < N; ++i) peer->getInputVariable(i)->setValue(in[i]);
                peer->process();
                sum += peer->getOutputVariable(0)->getValue();
#endif
            } else {
                std::fprintf(stderr, "bench_fuzzy: unknown contender '%s' (expected fuzzylite, static or runtime)\n", who.c_str());
                std::exit(2);
            }
        }
        return sum;
    }

    vigil_bench::bench_case make() {
        vigil_bench::bench_case c;
#if VIGIL_HAVE_FUZZYLITE
        c.peer = {"fuzzylite", [this] {
                      for (std::size_t i = 0; i < inputs.size(); ++i) {
                          for (std::size_t k = 0; k < N; ++k) peer->getInputVariable(k)->setValue(inputs[i][k]);
                          peer->process();
                          out_peer[i] = peer->getOutputVariable(0)->getValue();
                      }
                  }};
#endif
        c.ours.push_back({"static engine", [this] {
                              for (std::size_t i = 0; i < inputs.size(); ++i) out_static[i] = static_engine.evaluate(inputs[i])[0];
                          }});
        c.ours.push_back({"runtime engine", [this] {
                              std::array<double, 1> v{};
                              for (std::size_t i = 0; i < inputs.size(); ++i) {
                                  loaded.evaluate(inputs[i], v, ws);
                                  out_runtime[i] = v[0];
                              }
                          }});
#if VIGIL_HAVE_FUZZYLITE
        c.outputs = [this] {
            double diff = 0;
            for (std::size_t i = 0; i < inputs.size(); ++i)
                diff = std::max({diff, std::abs(out_static[i] - out_peer[i]), std::abs(out_runtime[i] - out_peer[i])});
            return vigil_bench::max_difference(diff, 1e-9);
        };
#else
        c.note = "fuzzylite not installed: vigil's times only";
#endif
        return c;
    }
};

}  // namespace

int main(int argc, char** argv) {
    std::mt19937 rng(2017);
    std::uniform_real_distribution<double> yaw(-65, 65), pitch(-45, 45), dist(0, 100), ang(-60, 60), coin(0, 1);
    std::vector<std::array<double, 3>> three(1000);
    for (auto& x : three) x = {yaw(rng), dist(rng), ang(rng)};
    std::vector<std::array<double, 8>> eight(1000);
    for (auto& x : eight)
        x = {yaw(rng), pitch(rng), pitch(rng), coin(rng) < 0.2 ? 1.0 : 0.0, coin(rng) < 0.2 ? 1.0 : 0.0,
             coin(rng) < 0.2 ? 1.0 : 0.0, dist(rng), ang(rng)};
    if (argc >= 4 && std::string(argv[1]) == "--instructions") {
        int resolution = 100;
        bool eight_inputs = false;
        for (int i = 4; i < argc; ++i) {
            if (std::string(argv[i]) == "--resolution" && i + 1 < argc) resolution = std::atoi(argv[++i]);
            else if (std::string(argv[i]) == "--eight") eight_inputs = true;
        }
        const long count = std::atol(argv[3]);
        double sum = 0;
        if (eight_inputs) {
            const auto e8 = fz::mamdani(fz::inputs(cr::yaw, cr::pitch, cr::roll, cr::eye, cr::yawning, cr::nodding, cr::distance, cr::angle),
                                        fz::outputs(cr::risk.with(fz::centroid(resolution))), cr::eight_input_rules());
            fuzzy_case<8, std::remove_cv_t<decltype(e8)>> c(e8, eight, true, "eight");
            sum = c.run_instructions(argv[2], count);
        } else {
            const auto e3 = fz::mamdani(fz::inputs(cr::yaw, cr::distance, cr::angle),
                                        fz::outputs(cr::risk.with(fz::centroid(resolution))), fz::rules(cr::three_input_rules()));
            fuzzy_case<3, std::remove_cv_t<decltype(e3)>> c(e3, three, false, "three");
            sum = c.run_instructions(argv[2], count);
        }
        std::printf("%s: %ld evaluations at resolution %d, checksum %.17g\n", argv[2], count, resolution, sum);
        return 0;
    }
    vigil_bench::harness h(argc, argv, "bench_fuzzy: vigil's fuzzy engines vs fuzzylite 6, 1000 evaluations a call");
    for (int resolution : {100, 1000}) {
        const std::string res = " res " + std::to_string(resolution);
        const auto e3 = fz::mamdani(fz::inputs(cr::yaw, cr::distance, cr::angle),
                                    fz::outputs(cr::risk.with(fz::centroid(resolution))), fz::rules(cr::three_input_rules()));
        std::unique_ptr<fuzzy_case<3, std::remove_cv_t<decltype(e3)>>> c3;
        h.add("45 rules, 3 inputs" + res, [&] {
            c3 = std::make_unique<fuzzy_case<3, std::remove_cv_t<decltype(e3)>>>(e3, three, false, "three");
            return c3->make();
        });
        const auto e8 = fz::mamdani(fz::inputs(cr::yaw, cr::pitch, cr::roll, cr::eye, cr::yawning, cr::nodding, cr::distance, cr::angle),
                                    fz::outputs(cr::risk.with(fz::centroid(resolution))), cr::eight_input_rules());
        std::unique_ptr<fuzzy_case<8, std::remove_cv_t<decltype(e8)>>> c8;
        h.add("63 rules, 8 inputs" + res, [&] {
            c8 = std::make_unique<fuzzy_case<8, std::remove_cv_t<decltype(e8)>>>(e8, eight, true, "eight");
            return c8->make();
        });
    }
    return h.finish();
}
