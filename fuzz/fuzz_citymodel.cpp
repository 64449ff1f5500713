// libFuzzer target: city models (readCityModel: CityGML through the libcitygml module after the
// libxml2 well-formedness check, CityJSON), then the model's meshes. Inputs starting with '<' are
// read as .gml, others as .city.json.
#include "fuzz_input.h"
#include "io/city_model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool xml = size > 0 && data[0] == '<';
    const std::string& path = xml ? fenestra::fuzz::writeInput<0>(data, size, ".gml") : fenestra::fuzz::writeInput<1>(data, size, ".city.json");
    fenestra::fuzz::expectOnlyFenestraErrors([&] {
        const fenestra::CityModel m = fenestra::readCityModel(path);
        std::vector<std::string> ids;
        for (const auto& o : m.objects) ids.push_back(o.id);
        (void)fenestra::cityObjectsMesh(m, ids);
    });
    return 0;
}
