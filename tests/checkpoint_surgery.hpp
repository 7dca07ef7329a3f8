// Crafting checkpoints for the tests: a checkpoint's payload as a list of named fields (the format
// of io/checkpoint_file.cpp, read here independently), any field replaced, and the payload encoded
// again, so that a test can hand the resume path a checkpoint that is well-formed but lies.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace dem2d::test {

struct RawField {
    std::string name;
    char code = 0;
    std::uint8_t elementSize = 0;
    std::uint64_t count = 0;
    std::string bytes;
};

class CheckpointPayload {
public:
    // The payload of a checkpoint file's bytes (after the 20-byte header, before the 8-byte checksum).
    static CheckpointPayload ofFile(const std::string& file) {
        if (file.size() < 28) throw std::invalid_argument("not a checkpoint");
        return CheckpointPayload(file.substr(20, file.size() - 28));
    }

    explicit CheckpointPayload(const std::string& payload) {
        std::size_t at = 0;
        auto take = [&](void* out, std::size_t n) {
            if (at + n > payload.size()) throw std::invalid_argument("payload ends inside a field");
            std::memcpy(out, payload.data() + at, n);
            at += n;
        };
        while (at < payload.size()) {
            RawField f;
            std::uint16_t nameLength = 0;
            take(&nameLength, 2);
            f.name = payload.substr(at, nameLength);
            at += nameLength;
            take(&f.code, 1);
            take(&f.elementSize, 1);
            take(&f.count, 8);
            f.bytes = payload.substr(at, f.count * f.elementSize);
            at += f.bytes.size();
            fields_.push_back(std::move(f));
        }
    }

    RawField& field(const std::string& name) {
        for (RawField& f : fields_)
            if (f.name == name) return f;
        throw std::invalid_argument("no field " + name);
    }
    bool has(const std::string& name) const {
        for (const RawField& f : fields_)
            if (f.name == name) return true;
        return false;
    }

    template <class T>
    T get(const std::string& name, std::size_t index = 0) {
        T v;
        std::memcpy(&v, field(name).bytes.data() + index * sizeof(T), sizeof(T));
        return v;
    }
    template <class T>
    void set(const std::string& name, T value, std::size_t index = 0) {
        RawField& f = field(name);
        if (sizeof(T) != f.elementSize) throw std::invalid_argument(name + ": another element size");
        std::memcpy(f.bytes.data() + index * sizeof(T), &value, sizeof(T));
    }
    // Drops the last `n` elements of an array field.
    void shorten(const std::string& name, std::uint64_t n) {
        RawField& f = field(name);
        f.count -= n;
        f.bytes.resize(f.count * f.elementSize);
    }

    std::string encoded() const {
        std::string out;
        for (const RawField& f : fields_) {
            const auto nameLength = static_cast<std::uint16_t>(f.name.size());
            out.append(reinterpret_cast<const char*>(&nameLength), 2);
            out += f.name;
            out += f.code;
            out += static_cast<char>(f.elementSize);
            out.append(reinterpret_cast<const char*>(&f.count), 8);
            out += f.bytes;
        }
        return out;
    }

private:
    std::vector<RawField> fields_;
};

}  // namespace dem2d::test
