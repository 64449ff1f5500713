// libFuzzer target: action scripts (model/actions/script.h), parsed in memory (running the lines
// would write files wherever a script says, so the fuzzer stops at the parse).
#include "fuzz_input.h"
#include "model/actions/script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::parseScript(text, "fuzz.fscript", "/nonexistent"); });
    return 0;
}
