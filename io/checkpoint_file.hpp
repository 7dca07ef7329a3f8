// Binary checkpoint container: magic, format version, payload length, payload, FNV-1a checksum.
// The payload is a sequence of named, typed fields, so that a build with another layout is
// refused by the name of the first field that differs. Damaged, truncated or foreign files are
// refused before anything is used.
#pragma once

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace dem2d {

// Version 2: named fields (version 1 was a raw struct dump and is no longer read).
inline constexpr std::uint32_t c_checkpointVersion = 2;

class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The one-letter type code of a field's elements: a field is refused when it was
// written with another element type or size.
template <class T>
constexpr char fieldTypeCode() {
    using U = std::remove_cv_t<T>;
    if constexpr (std::is_enum_v<U>) return fieldTypeCode<std::underlying_type_t<U>>();
    else if constexpr (std::is_same_v<U, double>) return 'd';
    else if constexpr (std::is_same_v<U, float>) return 'f';
    else if constexpr (std::is_same_v<U, char>) return 'c';
    else if constexpr (std::is_same_v<U, bool>) return 'b';
    else if constexpr (std::is_integral_v<U> && std::is_signed_v<U>) return 'i';
    else if constexpr (std::is_integral_v<U> && std::is_unsigned_v<U>) return 'u';
    else static_assert(sizeof(U) == 0, "checkpoint fields hold numbers, booleans, enums and characters");
}

// Appends named fields (a scalar, an array or a string) to a payload. Each field records its
// name, element type code, element size and count.
class FieldWriter {
public:
    template <class T>
    void put(std::string_view name, const T& value) {
        record(name, fieldTypeCode<T>(), sizeof(T), 1, &value);
    }
    template <class Vector>
    void putArray(std::string_view name, const Vector& v) {
        using T = typename Vector::value_type;
        record(name, fieldTypeCode<T>(), sizeof(T), v.size(), v.data());
    }
    void putString(std::string_view name, const std::string& s) { putArray(name, s); }
    const std::vector<char>& bytes() const { return bytes_; }

private:
    void record(std::string_view name, char code, std::size_t elementSize, std::size_t count, const void* data);
    std::vector<char> bytes_;
};

// Reads the fields of a payload by name, in any order. Throws CheckpointError naming the field
// when it is missing or was written with another type, size or count; requireAllRead() refuses
// fields this build does not know.
class FieldReader {
public:
    // source names the file in messages.
    FieldReader(std::vector<char> bytes, std::string source);

    bool has(std::string_view name) const { return fields_.count(std::string(name)) != 0; }
    template <class T>
    T get(std::string_view name) {
        const Field& f = find(name, fieldTypeCode<T>(), sizeof(T));
        if (f.count != 1) throw CheckpointError(fieldMessage(name, "holds " + std::to_string(f.count) + " values, expected 1"));
        if constexpr (std::is_same_v<T, bool>) {
            // a byte other than 0 or 1 is not a bool: loading it as one would be undefined
            std::uint8_t byte = 0;
            std::memcpy(&byte, bytes_.data() + f.offset, 1);
            if (byte > 1) throw CheckpointError(fieldMessage(name, "holds the byte " + std::to_string(byte) + ", not a boolean"));
            return byte == 1;
        } else {
            T value;
            std::memcpy(&value, bytes_.data() + f.offset, sizeof(T));
            return value;
        }
    }
    template <class Vector>
    void getArray(std::string_view name, Vector& v) {
        using T = typename Vector::value_type;
        const Field& f = find(name, fieldTypeCode<T>(), sizeof(T));
        v.resize(f.count);
        if (f.count > 0) std::memcpy(v.data(), bytes_.data() + f.offset, f.count * sizeof(T));  // data() may be null when empty
    }
    template <class Vector>
    Vector getArray(std::string_view name) {
        Vector v;
        getArray(name, v);
        return v;
    }
    std::string getString(std::string_view name) { return getArray<std::string>(name); }
    // Names of the fields that start with prefix, in the order they were written.
    std::vector<std::string> namesWithPrefix(std::string_view prefix) const;
    // Throws CheckpointError naming the first field that was never read.
    void requireAllRead() const;

private:
    struct Field {
        char code;
        std::size_t elementSize, count, offset;
        std::size_t order;
        bool read = false;
    };
    const Field& find(std::string_view name, char code, std::size_t elementSize);
    std::string fieldMessage(std::string_view name, const std::string& problem) const;

    std::vector<char> bytes_;
    std::string source_;
    std::map<std::string, Field, std::less<>> fields_;
};

std::uint64_t fnv1a64(const char* data, std::size_t size);

// Writes atomically: header, payload, checksum.
void writeCheckpointFile(const std::string& path, const FieldWriter& payload);

// Verifies magic, version, length and checksum; throws CheckpointError naming the problem.
FieldReader readCheckpointFile(const std::string& path);

}  // namespace dem2d
