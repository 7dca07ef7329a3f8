// A thread team for the step's in-order path: one OpenMP region whose first thread (the leader) runs
// the stage table and hands out loops of pieces; the others wait for the next loop, spinning for a
// bounded time, then sleeping. Why not the region's taskloops: a step of the paper's cell or of 32k
// grains is ~20 loops of a few microseconds each, and a task per piece, handed to a thread that
// sleeps under passive waiting, cost about what the second core gained (docs/history/performance.md).
// Each member owns a contiguous share of every loop's pieces and claims its own first, so the same
// grains stay on the same core from stage to stage and step to step; a member that has finished its
// share takes pieces from the others' (in a plain loop once their owners had the spin budget to
// start), so one that is descheduled delays a loop by no more than that. Which member runs
// a piece never changes a result: the caller fixes the pieces and the order their results merge.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

namespace dem2d {

// A non-owning reference to a callable of a piece index: a loop hands it out without allocating.
class PieceBody {
public:
    template <class F>
    explicit PieceBody(F& f)
        : object_(const_cast<void*>(static_cast<const void*>(&f))),
          call_([](void* o, std::size_t k) { (*static_cast<F*>(o))(k); }) {}
    void operator()(std::size_t k) const { call_(object_, k); }

private:
    friend class ThreadTeam;
    void* object_;
    void (*call_)(void*, std::size_t);
};

// Pieces that must keep an order: piece k may start once each of its predecessors has finished
// (predecessors[predecessorStart[k] .. predecessorStart[k + 1]), all lower than k). Member m
// takes, in this order, pieces sharePieces[shareStart[m] .. shareStart[m + 1]) (increasing).
struct PieceOrder {
    const std::uint32_t* predecessorStart;
    const std::uint32_t* predecessors;
    const std::uint32_t* shareStart;  // members() + 1 entries
    const std::uint32_t* sharePieces;
};

class ThreadTeam {
public:
    // How long a member waiting for the next loop spins before it sleeps: longer than the gaps
    // inside a step (a few microseconds of the leader's sequential work), shorter than a profile
    // sample or a checkpoint, during which the member should leave its core alone.
    static constexpr std::chrono::microseconds c_defaultSpin{50};

    explicit ThreadTeam(std::chrono::nanoseconds spin = c_defaultSpin) : spin_(spin) {}
    ThreadTeam(const ThreadTeam&) = delete;
    ThreadTeam& operator=(const ThreadTeam&) = delete;

    // Runs leader() on the calling thread, with the other threads of a new OpenMP region serving
    // the loops it hands out (forEach) until it returns. Rethrows what leader() threw.
    void lead(const std::function<void()>& leader);
    // On the leader: body(k) for k in [0, count), each exactly once, on whichever members are free;
    // returns when every piece has finished. Rethrows the first exception a piece threw. Outside
    // lead() or from inside a piece, the pieces run in order on the calling thread.
    // shareStarts (members() + 1 entries, from 0 to count), if given, says which pieces each member
    // takes first: the pieces whose data the member's earlier loops touched.
    void forEach(std::size_t count, PieceBody body, const std::size_t* shareStarts = nullptr);
    // As forEach, each piece started only once its predecessors (order) have finished. A member
    // takes the next piece of a share only when it is ready, so no member waits holding a piece,
    // and the lowest unfinished piece is always ready: the loop cannot deadlock.
    void forEachInOrder(std::size_t count, PieceBody body, const PieceOrder& order);
    // the members of the current region (1 outside one)
    int members() const { return members_; }
    // The first piece of member m's share of a plain loop of `count` pieces (members + 1: past the last).
    static std::size_t shareBegin(std::size_t count, std::size_t m, std::size_t members) { return count * m / members; }
    // members that served at least one piece since the team was made (the leader counts as one)
    int membersSeen() const { return membersSeen_.load(std::memory_order_relaxed); }

private:
    static constexpr std::uint32_t c_closed = 0xffffffffu;
    struct LoopKind {
        bool ordered = false;
        std::size_t count = 0;  // pieces (ordered loops: a position that names a larger one is stale)
        PieceOrder order{};
    };
    void serve(int member);
    void close();
    // Claims and runs pieces of loop `loop`, its own share first, until none is left or a later
    // loop is posted; how many it ran.
    std::size_t runPieces(std::uint32_t loop, int member);
    std::size_t runOrderedPieces(std::uint32_t loop, int member, const LoopKind& kind);
    // outside lead(), with one member, or from inside a piece: a loop runs in order on this thread
    bool runsInPlace() const;
    // posts a loop whose member m takes positions [begin(m), end(m)) first
    template <class Begin, class End>
    std::uint32_t post(PieceBody body, const LoopKind& kind, Begin&& begin, End&& end);
    void finish(std::size_t count);
    void runPiece(std::size_t piece);
    std::chrono::steady_clock::duration sincePost() const;
    bool ready(std::uint32_t piece, std::uint32_t loop, const PieceOrder& order) const;
    void keepFailure();

    // (loop << 32) | next unclaimed piece of one member's share, a cache line each: a claim names
    // its loop, so a member that wakes late can never take a piece of the next loop for one of the last
    struct alignas(64) ShareClaim {
        std::atomic<std::uint64_t> word{0};
        std::atomic<std::size_t> end{0};  // the share's last position + 1 (see post)
    };

    std::chrono::nanoseconds spin_;
    int members_ = 1;
    bool leading_ = false;
    std::unique_ptr<ShareClaim[]> claims_;  // one per member, while the team leads a region
    // What the leader writes at each post, on one cache line of its own, and each counter the
    // members write on another: a loop's hand-off moves as few lines between cores as it can.
    alignas(64) std::atomic<std::uint32_t> posted_{0};  // the newest loop's number (members wait on it), or c_closed
    std::atomic<std::chrono::steady_clock::rep> postedAt_{0};  // the current loop's post (steady_clock ticks)
    // the current loop, read by members before they claim (atomic: a late member may read them
    // while the leader writes the next loop's; its claim then fails and it reads again)
    std::atomic<void*> object_{nullptr};
    std::atomic<void (*)(void*, std::size_t)> call_{nullptr};
    // per piece, the loop in which it finished (ordered loops); arrays outgrown stay allocated until
    // the team ends, as a member that woke late may still read one
    std::atomic<std::atomic<std::uint32_t>*> finishedIn_{nullptr};
    alignas(64) std::atomic<std::size_t> finished_{0};  // pieces of the current loop that have finished
    // members inside a loop's claims: the leader returns from a loop only once none is, so that no
    // member still reads a loop's order when the leader goes on to change it
    alignas(64) std::atomic<int> claiming_{0};
    alignas(64) std::atomic<int> sleepers_{0};
    std::atomic<int> membersSeen_{1};
    std::size_t finishedInSize_ = 0;
    std::vector<std::unique_ptr<std::atomic<std::uint32_t>[]>> finishedInArrays_;
    // what a loop is, by the parity of its number: a member that woke late and still reads loop L's
    // while the leader posts L + 1 reads the other one (a member inside loop L holds up L + 2: finish)
    LoopKind kinds_[2];
    std::mutex failureLock_;
    std::exception_ptr failure_;
};

}  // namespace dem2d
