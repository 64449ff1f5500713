// libFuzzer target: project files: JSON, then the validating document loader.
#include "fuzz_input.h"
#include "model/project_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& path = fenestra::fuzz::writeInput(data, size, ".fenestra");
    fenestra::fuzz::expectOnlyFenestraErrors([&] { (void)fenestra::loadProject(path); });
    return 0;
}
