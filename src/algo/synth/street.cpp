#include "algo/synth/street.h"

#include "model/error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace fenestra::synth {

namespace {

// A small deterministic generator so the street is the same on every platform (std::uniform_*
// distributions are not specified bit for bit).
class Dice {
public:
    explicit Dice(std::uint64_t seed) : m_state(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
    std::uint64_t next() {
        m_state ^= m_state >> 12;
        m_state ^= m_state << 25;
        m_state ^= m_state >> 27;
        return m_state * 2685821657736338717ull;
    }
    double uniform(double lo, double hi) { return lo + (hi - lo) * (static_cast<double>(next() >> 11) / 9007199254740992.0); }
    int integer(int lo, int hi) { return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1)); }
    double step(double lo, double hi, double quantum) { return std::round(uniform(lo, hi) / quantum) * quantum; }

private:
    std::uint64_t m_state;
};

const StreetTemplate& tpl(const char* name) {
    for (const StreetTemplate& t : streetTemplates())
        if (t.name == name) return t;
    throw InvalidArgumentError(std::string("street template ") + name);
}

StreetBuilding makeBuilding(int index, Dice& dice, double x, const glm::dvec3& worldOrigin) {
    StreetBuilding s;
    char id[32];
    std::snprintf(id, sizeof id, "street-%04d", index);
    s.id = id;
    static const char* kinds[] = {"terrace", "shops", "balconies", "gabled"};
    s.kind = kinds[index % 4];
    BuildingSpec& b = s.spec;
    b.name = s.id;
    const int columns = dice.integer(3, 7);
    const double pitch = dice.step(2.8, 3.6, 0.1);
    b.width = columns * pitch;
    b.depth = dice.step(9.0, 14.0, 0.5);
    const int upper = dice.integer(2, 5);
    const double ground = s.kind == "shops" ? dice.step(4.2, 4.6, 0.1) : dice.step(3.3, 3.8, 0.1);
    const double storey = dice.step(3.0, 3.3, 0.1);
    b.floorHeights.assign(1, ground);
    for (int f = 0; f < upper; ++f) b.floorHeights.push_back(storey);
    b.parapet = dice.step(0.0, 0.8, 0.2);
    b.origin = worldOrigin + glm::dvec3(x, 0.0, 0.0);
    b.scanner.mode = ScannerMode::Mobile;
    b.scanner.distance = dice.step(8.0, 12.0, 0.5);
    b.scanner.extend = 2.0;

    WallSpec& front = b.walls[0];
    front.grid.columns = columns;
    static const char* windowNames[] = {"street_window_a", "street_window_b", "street_window_c"};
    const StreetTemplate& win = tpl(windowNames[dice.integer(0, 2)]);
    front.grid.windowWidth = win.width;
    front.grid.windowHeight = win.height;
    front.grid.sill = 0.9;
    front.grid.depth = win.depth;
    for (int f = 1; f <= upper; ++f) front.grid.floors.push_back(f);
    const std::vector<double> lines = b.floorLines();
    const int doorColumn = dice.integer(0, columns - 1);
    const StreetTemplate& doorT = tpl("street_door");
    Opening door;
    door.width = doorT.width;
    door.height = doorT.height;
    door.u = (doorColumn + 0.5) * pitch - door.width / 2;
    door.v = 0.0;
    door.depth = doorT.depth;
    door.floor = 0;
    door.column = doorColumn;
    front.doors.push_back(door);
    for (int c = 0; c < columns; ++c) {
        if (c == doorColumn) continue;
        Opening w;
        if (s.kind == "shops") {  // shop windows: wide, low sills
            const StreetTemplate& shop = tpl("street_shop");
            w.width = shop.width;
            w.height = shop.height;
            w.v = 0.6;
            w.depth = shop.depth;
        } else {
            w.width = front.grid.windowWidth;
            w.height = front.grid.windowHeight;
            w.v = 0.9;
            w.depth = front.grid.depth;
        }
        w.u = (c + 0.5) * pitch - w.width / 2;
        w.floor = 0;
        w.column = c;
        front.windows.push_back(w);
    }
    if (s.kind == "balconies" && upper >= 2)
        for (int f = 2; f <= upper; ++f)
            for (int c = 1; c < columns; c += 3) {
                Balcony bal;
                bal.width = std::min(pitch * 0.9, 2.6);
                bal.u = (c + 0.5) * pitch - bal.width / 2;
                bal.v = lines[static_cast<std::size_t>(f)];
                bal.depth = 1.0;
                front.balconies.push_back(bal);
            }
    // A stepped gable: the top storey stands only over the middle columns (the outline steps in by
    // one column on each side), so the top window row is narrower than the wall.
    if (s.kind == "gabled" && columns >= 3 && upper >= 2) {
        const double top = lines[lines.size() - 2];
        const double rise = b.height() - top;
        front.cutouts.push_back({0.0, top, pitch, rise});
        front.cutouts.push_back({b.width - pitch, top, pitch, rise});
    }
    // Side and back walls: a plain grid, so a scanner that turns its profiles sees windows there too.
    const StreetTemplate& back = tpl("street_window_a");
    b.walls[2].grid = {columns, back.width, back.height, 1.0, back.depth, {}, {}};
    return s;
}

}  // namespace

const std::vector<StreetTemplate>& streetTemplates() {
    static const std::vector<StreetTemplate> t = {{"street_window_a", 1.2, 1.5, 0.2},
                                                  {"street_window_b", 1.4, 1.8, 0.25},
                                                  {"street_window_c", 1.3, 1.6, 0.2},
                                                  {"street_shop", 2.2, 2.4, 0.15},
                                                  {"street_door", 1.2, 2.4, 0.3}};
    return t;
}

std::vector<StreetBuilding> makeStreet(int n, std::uint64_t seed, glm::dvec3 worldOrigin) {
    if (n < 1 || n > 500) throw InvalidArgumentError("--street: give 1 to 500 buildings");
    Dice dice(seed);
    std::vector<StreetBuilding> out;
    double x = 0.0;
    for (int i = 0; i < n; ++i) {
        out.push_back(makeBuilding(i, dice, x, worldOrigin));
        x += out.back().spec.width + dice.step(0.0, 2.0, 0.5);
    }
    return out;
}

StreetOutput synthesizeStreet(const std::vector<StreetBuilding>& street, std::size_t pointsPerBuilding, double sigma, std::uint64_t seed) {
    StreetOutput out;
    out.buildings = street;
    for (std::size_t i = 0; i < street.size(); ++i) {
        SynthSettings st;
        st.scan.targetPoints = pointsPerBuilding;
        st.scan.sigma = sigma;
        st.scan.seed = seed + i;
        st.occluders = OccluderPreset::Spec;
        out.scans.push_back(synthesize(street[i].spec, st));
    }
    return out;
}

}  // namespace fenestra::synth
