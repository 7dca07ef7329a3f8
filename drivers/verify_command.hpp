// `dem2d verify PROFILE`: the reproducibility checks a user runs on their own scene. From the
// state a run of the profile starts from, the same steps are taken by the scalar reference kernel
// on one thread, by the kernel the profile selects on one and on T threads, and by that kernel
// stopped half-way, checkpointed and resumed; every per-grain field and contact spring is compared
// at every step. Double-precision kernels, thread counts and resumption must agree bit for bit;
// reduced-precision kernels report how their difference grows. A fingerprint of the run can be
// written (--write-golden) and checked on another machine or build (--against).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kernels/kernel_table.hpp"

namespace dem2d {

struct VerifyOptions {
    std::string profilePath;
    std::vector<std::string> overrides;  // "section.key=value"
    std::string tierPath;                // a tier laid under the overrides; its [budget] bounds the observables
    std::uint64_t steps = 0;             // 0: 40 collision times, extended until 3 list rebuilds (at most 10x)
    int threads = 0;                     // 0: max(2, the hardware's)
    std::string outDirectory;            // "": <output.directory>-verify
    std::string writeGolden;             // write the fingerprint of the profile's kernel's run here
    std::string against;                 // compare the run with this fingerprint
    std::uint64_t goldenInterval = 0;    // steps between fingerprints; 0: steps / 20
    bool quiet = false;
    const ContactKernel* kernel = nullptr;  // tests: a planted variant in place of the profile's kernel
};

// The first difference between two runs of the same steps: at which step, in which grain (stable
// id; for a spring, its lower id) and field, and the two values.
struct FieldDifference {
    bool found = false;
    std::uint64_t step = 0;
    std::uint32_t grain = 0;
    std::string field;
    double a = 0, b = 0;
};

// One comparison of two runs: bitwise required (double precision, threads, resumption) or not
// (reduced precision: then the largest relative deviation of each field at every step, and its
// fitted exponential growth rate).
struct VerifyCheck {
    std::string name;
    bool bitwiseRequired = true;
    FieldDifference first;
    std::vector<std::string> fields;           // reduced precision: the fields of `deviation`
    std::vector<std::vector<double>> deviation;  // [step][field]: max |b - a| / max |a| over the grains
    std::vector<double> growthRate;            // per field: d ln(deviation) / dt where it grows (1/t0)
    bool passed() const { return !bitwiseRequired || !first.found; }
};

// A scene observable's mean over the verification, by the reference and by the profile's kernel.
struct ObservableComparison {
    std::string name;
    double reference = 0, referenceError = 0, selected = 0, selectedError = 0;
    double budget = 0;  // the tier's [budget], or 2 combined errors
    bool withinBudget() const;
};

struct VerifyReport {
    std::string profile, kernel, referenceKernel;
    std::size_t grains = 0;
    std::uint64_t steps = 0, rebuilds = 0;
    double dt = 0;
    int threads = 1;
    bool taskPipeline = false;  // the T-thread run went through the thread team (else it ran in order)
    std::vector<VerifyCheck> checks;
    std::vector<ObservableComparison> observables;
    std::string goldenWritten;       // path, when --write-golden
    FieldDifference goldenMismatch;  // when --against: the first fingerprint that differs
    std::string goldenSummary;       // what --against found, in words
    bool goldenChecked = false;
    int exitCode() const;            // 0 pass, 4 a bitwise check or the golden comparison failed
};

// Runs the verification (no file written but the golden one); throws on bad input.
VerifyReport runVerification(const VerifyOptions& options);

// `dem2d verify`: runs it, prints the table, writes verify.toml and verify_deviation.csv into the
// output directory; returns the exit code.
int verifyProfile(const VerifyOptions& options);

}  // namespace dem2d
