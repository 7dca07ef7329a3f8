// The thread team's loops: a claim word per loop, a bounded spin, then a sleep on the loop number.
#include "thread_team.hpp"

#include <thread>

#include <omp.h>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dem2d {

namespace {

void relax() {
#if defined(__x86_64__) || defined(__i386__)
    _mm_pause();  // tells the core it spins: less power, the sibling hyperthread runs on
#endif
}

constexpr std::uint64_t claimWord(std::uint32_t loop, std::uint64_t next) { return (std::uint64_t{loop} << 32) | next; }

// Spins until done() holds, checking the clock every 64 pauses; past the spin budget, onLong()
// (a sleep or a yield) between checks.
template <class Done, class OnLong>
void waitUntil(Done&& done, std::chrono::nanoseconds spin, OnLong&& onLong) {
    const auto start = std::chrono::steady_clock::now();
    for (unsigned k = 1; !done(); ++k) {
        relax();
        if (k % 64 == 0 && std::chrono::steady_clock::now() - start > spin) {
            while (!done()) onLong();
            return;
        }
    }
}

}  // namespace

void ThreadTeam::lead(const std::function<void()>& leader) {
    posted_.store(0);
    std::exception_ptr failure;
#pragma omp parallel default(shared)
    {
#pragma omp single
        {
            members_ = omp_get_num_threads();
            claims_ = std::make_unique<ShareClaim[]>(static_cast<std::size_t>(members_));
        }  // its barrier: every member sees the shares
        if (omp_get_thread_num() == 0) {
            try {
                leader();
            } catch (...) {
                failure = std::current_exception();  // an exception may not leave the region
            }
            close();
        } else {
            serve(omp_get_thread_num());
        }
    }
    if (failure) std::rethrow_exception(failure);
}

void ThreadTeam::forEach(std::size_t count, PieceBody body, const std::size_t* shareStarts) {
    if (count == 0) return;
    std::uint32_t loop = posted_.load(std::memory_order_relaxed) + 1;  // only the leader writes it
    if (loop == c_closed) loop = 1;
    object_.store(body.object_, std::memory_order_relaxed);
    call_.store(body.call_, std::memory_order_relaxed);
    finished_.store(0, std::memory_order_relaxed);
    const auto members = static_cast<std::size_t>(members_);
    for (std::size_t m = 0; m < members; ++m) {
        const std::size_t begin = shareStarts ? shareStarts[m] : count * m / members;
        const std::size_t end = shareStarts ? shareStarts[m + 1] : count * (m + 1) / members;
        claims_[m].end.store(end, std::memory_order_relaxed);
        claims_[m].word.store(claimWord(loop, begin), std::memory_order_release);
    }
    posted_.store(loop);
    if (sleepers_.load() > 0) posted_.notify_all();
    runPieces(loop, 0);
    // the pieces others took: a member descheduled inside one is waited for without burning the core
    waitUntil([&] { return finished_.load(std::memory_order_acquire) == count; }, spin_, [] { std::this_thread::yield(); });
    if (failure_) {
        std::exception_ptr failure = failure_;
        failure_ = nullptr;
        std::rethrow_exception(failure);
    }
}

namespace {

enum class Claim { Piece, ShareDone, LoopEnded };

// Takes the next piece of one share of loop `loop`, whose pieces end at `end`.
Claim claimPiece(std::atomic<std::uint64_t>& claim, std::uint32_t loop, std::size_t end, std::size_t& piece) {
    std::uint64_t word = claim.load(std::memory_order_acquire);
    for (;;) {
        if ((word >> 32) != loop) return Claim::LoopEnded;  // a later loop is posted
        piece = static_cast<std::size_t>(word & 0xffffffffu);
        if (piece >= end) return Claim::ShareDone;
        if (claim.compare_exchange_weak(word, word + 1, std::memory_order_acq_rel, std::memory_order_acquire))
            return Claim::Piece;
    }
}

}  // namespace

std::size_t ThreadTeam::runPieces(std::uint32_t loop, int member) {
    std::size_t ran = 0;
    for (int k = 0; k < members_; ++k) {
        const int owner = (member + k) % members_;  // its own share first, then the next members'
        ShareClaim& share = claims_[static_cast<std::size_t>(owner)];
        std::size_t piece = 0;
        for (;;) {
            // the share's end is the loop's as long as its claim word names the loop (see forEach)
            const Claim got = claimPiece(share.word, loop, share.end.load(std::memory_order_relaxed), piece);
            if (got == Claim::LoopEnded) return ran;
            if (got == Claim::ShareDone) break;
            // the loop cannot end before this piece finishes, so its body is still the one posted
            try {
                call_.load(std::memory_order_relaxed)(object_.load(std::memory_order_relaxed), piece);
            } catch (...) {
                keepFailure();
            }
            finished_.fetch_add(1, std::memory_order_release);
            ++ran;
        }
    }
    return ran;
}

void ThreadTeam::serve(int member) {
    std::uint32_t seen = 0;
    bool served = false;
    for (;;) {
        std::uint32_t now = posted_.load(std::memory_order_acquire);
        waitUntil([&] { return (now = posted_.load(std::memory_order_acquire)) != seen; }, spin_, [&] {
            // the sleeper count and the loop number, both sequentially consistent: either the leader
            // sees this member asleep and wakes it, or the member sees the new loop and does not sleep
            sleepers_.fetch_add(1);
            posted_.wait(seen);
            sleepers_.fetch_sub(1);
        });
        if (now == c_closed) return;
        seen = now;
        if (runPieces(now, member) > 0 && !served) {
            served = true;
            membersSeen_.fetch_add(1, std::memory_order_relaxed);
        }
    }
}

void ThreadTeam::close() {
    posted_.store(c_closed);
    if (sleepers_.load() > 0) posted_.notify_all();
}

void ThreadTeam::keepFailure() {
    const std::lock_guard<std::mutex> lock(failureLock_);
    if (!failure_) failure_ = std::current_exception();
}

}  // namespace dem2d
