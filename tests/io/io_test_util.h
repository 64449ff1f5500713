#pragma once
// Helpers for the io tests: raw file writing (TempDir comes from common/temp_dir.h).

#include "common/temp_dir.h"
#include "model/error.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>

namespace fenestra::test {

inline void writeBytes(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class T>
void appendLE(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

template <class T>
void appendBE(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (std::size_t i = sizeof(T); i-- > 0;) s.push_back(b[i]);
}

/// Runs `f`, expects it to throw E, returns the message (empty and a test failure otherwise).
template <class E>
std::string messageOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << "unexpected exception type: " << e.what();
        return {};
    }
    ADD_FAILURE() << "no exception thrown";
    return {};
}

inline std::string sharedData(const std::string& rel) { return std::string(FENESTRA_SHARED_DATA) + "/" + rel; }
inline bool haveSharedData(const std::string& rel) { return std::filesystem::exists(sharedData(rel)); }

}  // namespace fenestra::test
