// A saved struct declares its fields once, as a visit over (name, member); the same declaration
// writes them into a checkpoint, reads them back and checks the numbers are finite.
//
//   template <class V> void visitFields(V& v, RigidWall& w) { v("z", w.z); v("vx", w.vx); ... }
//
// visited by SaveFields (FieldWriter), LoadFields (FieldReader) and FiniteFields (validation), each
// with a name prefix ("walls.bottom.").
#pragma once

#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "checkpoint_file.hpp"

namespace dem2d {

namespace detail {
template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};
template <>
struct IsVector<std::string> : std::true_type {};  // saved as an array of chars
}  // namespace detail

// Writes each visited field as prefix + name.
struct SaveFields {
    FieldWriter& writer;
    std::string prefix;
    template <class T>
    void operator()(const char* name, const T& value) {
        if constexpr (detail::IsVector<T>::value) writer.putArray(prefix + name, value);
        else writer.put(prefix + name, value);
    }
};

// Reads each visited field back (CheckpointError naming a missing or mistyped one).
struct LoadFields {
    FieldReader& reader;
    std::string prefix;
    template <class T>
    void operator()(const char* name, T& value) {
        if constexpr (detail::IsVector<T>::value) reader.getArray(prefix + name, value);
        else value = reader.get<T>(prefix + name);
    }
};

// Collects the names of the visited floating-point fields (scalars and arrays) that are not finite.
struct FiniteFields {
    std::string prefix;
    std::vector<std::string> notFinite;
    template <class T>
    void operator()(const char* name, const T& value) {
        if constexpr (std::is_floating_point_v<T>) {
            if (!std::isfinite(value)) notFinite.push_back(prefix + name);
        } else if constexpr (detail::IsVector<T>::value) {
            if constexpr (std::is_floating_point_v<typename T::value_type>)
                for (const auto x : value)
                    if (!std::isfinite(x)) {
                        notFinite.push_back(prefix + name);
                        break;
                    }
        }
    }
};

template <class S>
void saveFields(FieldWriter& w, const std::string& prefix, const S& s) {
    SaveFields v{w, prefix};
    visitFields(v, const_cast<S&>(s));  // the writer only reads
}

template <class S>
void loadFields(FieldReader& r, const std::string& prefix, S& s) {
    LoadFields v{r, prefix};
    visitFields(v, s);
}

// Throws CheckpointError naming every field of s that is not finite.
template <class S>
void requireFinite(const std::string& prefix, const S& s) {
    FiniteFields v{prefix, {}};
    visitFields(v, const_cast<S&>(s));
    if (v.notFinite.empty()) return;
    std::string names;
    for (const std::string& n : v.notFinite) names += (names.empty() ? "" : ", ") + n;
    throw CheckpointError("checkpoint fields that are not finite: " + names);
}

}  // namespace dem2d
