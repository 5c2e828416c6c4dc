// Fuzz target: the vigil cascade format reader (vigil/haar/binary.hpp). The checksum would stop
// almost every mutated input at the door, so the input is decoded twice: as it is, and with its
// last four bytes replaced by the right CRC-32, which lets the fuzzer reach the tables. A cascade
// that decodes must also re-encode to the same bytes and be safe to run over a small image; the
// try_ and throwing forms of the decoder must agree.
#include <algorithm>
#include <cstdint>
#include <vector>
#include <vigil/haar/binary.hpp>

#include "fuzz_target.hpp"
#include "run_cascade.hpp"

namespace {
void decode_and_run(std::span<const std::uint8_t> bytes) {
    const auto c = vigil_fuzz::agree(vigil::try_decode_cascade(bytes, "fuzz input"),
                                     [&] { return vigil::decode_cascade(bytes, "fuzz input"); });
    if (!c) return;
    if (vigil::encode_cascade(*c) != std::vector<std::uint8_t>(bytes.begin(), bytes.end())) __builtin_trap();
    vigil_fuzz::run_cascade(*c);
}
}  // namespace

VIGIL_FUZZ_TARGET({
    const std::span<const std::uint8_t> raw(data, size);
    decode_and_run(raw);
    if (size >= 4) {
        std::vector<std::uint8_t> patched(raw.begin(), raw.end());
        const std::uint32_t crc = vigil::crc32(raw.first(size - 4));
        for (int k = 0; k < 4; ++k) patched[size - 4 + static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(crc >> (8 * k));
        if (!std::equal(patched.begin(), patched.end(), raw.begin())) decode_and_run(patched);  // not twice
    }
})
