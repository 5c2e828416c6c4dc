// Shared by the fuzz targets: a parser may reject its input with vigil::error (that is the
// documented answer to bad input); anything else — a crash, a sanitizer report, another exception,
// a hang — is a bug the fuzzer reports.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vigil/core/error.hpp>

#define VIGIL_FUZZ_TARGET(body)                                                           \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {  \
        const std::string_view input(reinterpret_cast<const char*>(data), size);         \
        (void)input;                                                                      \
        try {                                                                             \
            body                                                                          \
        } catch (const vigil::error&) {                                                   \
        }                                                                                 \
        return 0;                                                                         \
    }

namespace vigil_fuzz {

/// `outcome` is a try_ form's result for an input, `throwing` calls the plain form on the same
/// input. Traps unless they agree (the error policy of vigil/core/error.hpp): both fail with the
/// same message, or both succeed with equal values (where the values compare). Returns `outcome`.
template <class Result, class Throwing>
Result agree(Result outcome, Throwing&& throwing) {
    try {
        const auto value = throwing();
        if (!outcome) __builtin_trap();  // the try_ form failed where the plain form did not
        if constexpr (requires { value == *outcome; })
            if (!(value == *outcome)) __builtin_trap();
    } catch (const vigil::error& e) {
        if (outcome || std::string_view(e.what()) != outcome.message()) __builtin_trap();
    }
    return outcome;
}

}  // namespace vigil_fuzz
