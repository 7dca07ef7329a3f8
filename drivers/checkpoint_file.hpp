// Binary checkpoint container: magic, format version, payload length, payload, FNV-1a checksum.
// Damaged, truncated or foreign files are refused before anything is used.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace dem2d {

inline constexpr std::uint32_t c_checkpointVersion = 1;

class CheckpointError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Appends plain values and arrays to a byte payload.
class PayloadWriter {
public:
    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const char*>(&value);
        bytes_.insert(bytes_.end(), p, p + sizeof(T));
    }
    template <class Vector>
    void putArray(const Vector& v) {
        put<std::uint64_t>(v.size());
        if (v.empty()) return;
        const auto* p = reinterpret_cast<const char*>(v.data());
        bytes_.insert(bytes_.end(), p, p + v.size() * sizeof(typename Vector::value_type));
    }
    void putString(const std::string& s) { putArray(s); }
    const std::vector<char>& bytes() const { return bytes_; }

private:
    std::vector<char> bytes_;
};

// Reads back what PayloadWriter wrote; throws CheckpointError past the end.
class PayloadReader {
public:
    explicit PayloadReader(std::vector<char> bytes) : bytes_(std::move(bytes)) {}
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        T value;
        std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
        offset_ += sizeof(T);
        return value;
    }
    template <class Vector>
    void getArray(Vector& v) {
        const auto n = get<std::uint64_t>();
        const std::size_t size = n * sizeof(typename Vector::value_type);
        need(size);
        v.resize(n);
        if (size > 0) std::memcpy(v.data(), bytes_.data() + offset_, size);  // data() may be null when empty
        offset_ += size;
    }
    std::string getString() {
        std::string s;
        getArray(s);
        return s;
    }
    bool atEnd() const { return offset_ == bytes_.size(); }

private:
    void need(std::size_t n) const {
        if (offset_ + n > bytes_.size()) throw CheckpointError("checkpoint payload ends early");
    }
    std::vector<char> bytes_;
    std::size_t offset_ = 0;
};

std::uint64_t fnv1a64(const char* data, std::size_t size);

// Writes atomically: header, payload, checksum.
void writeCheckpointFile(const std::string& path, const PayloadWriter& payload);

// Verifies magic, version, length and checksum; throws CheckpointError naming the problem.
PayloadReader readCheckpointFile(const std::string& path);

}  // namespace dem2d
