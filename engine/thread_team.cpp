// The thread team's loops: a claim word per loop, a bounded spin, then a sleep on the loop number.
#include "thread_team.hpp"

#include <stdexcept>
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

thread_local bool t_insidePiece = false;  // this thread runs a piece of some team's loop

}  // namespace

void ThreadTeam::lead(const std::function<void()>& leader) {
    if (leading_) throw std::logic_error("ThreadTeam::lead: this team already leads a region");
    leading_ = true;
    posted_.store(0);
    // finish stamps are loop numbers, which start again at 1: old arrays would pass ready() early
    finishedInArrays_.clear();
    finishedIn_.store(nullptr);
    finishedInSize_ = 0;
    claims_ = std::make_unique<ShareClaim[]>(static_cast<std::size_t>(omp_get_max_threads()));
    std::exception_ptr failure;
#pragma omp parallel default(shared)
    {
#pragma omp single
        members_ = omp_get_num_threads();  // its barrier: every member sees it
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
    members_ = 1;
    claims_.reset();
    leading_ = false;
    if (failure) std::rethrow_exception(failure);
}

bool ThreadTeam::runsInPlace() const { return claims_ == nullptr || members_ < 2 || t_insidePiece; }

template <class Begin, class End>
std::uint32_t ThreadTeam::post(PieceBody body, const LoopKind& kind, Begin&& begin, End&& end) {
    std::uint32_t loop = posted_.load(std::memory_order_relaxed) + 1;  // only the leader writes it
    if (loop == c_closed) loop = 1;                                    // 0 is no loop: see below
    kinds_[loop % 2] = kind;
    object_.store(body.object_, std::memory_order_relaxed);
    call_.store(body.call_, std::memory_order_relaxed);
    finished_.store(0, std::memory_order_relaxed);
    postedAt_.store(std::chrono::steady_clock::now().time_since_epoch().count(), std::memory_order_relaxed);
    const auto members = static_cast<std::size_t>(members_);
    // Every share's claim word to "no loop" first, then its end, then the new loop's word. A member
    // that read the last loop's word and then this loop's end cannot take a piece with them: its
    // claim (a read-modify-write, after the end's acquire) sees at least "no loop" and fails.
    for (std::size_t m = 0; m < members; ++m) claims_[m].word.store(claimWord(0, 0), std::memory_order_release);
    for (std::size_t m = 0; m < members; ++m) claims_[m].end.store(end(m), std::memory_order_release);
    for (std::size_t m = 0; m < members; ++m) claims_[m].word.store(claimWord(loop, begin(m)), std::memory_order_release);
    posted_.store(loop);
    if (sleepers_.load() > 0) posted_.notify_all();
    return loop;
}

void ThreadTeam::finish(std::size_t count) {
    // the pieces others took: a member descheduled inside one is waited for without burning the core
    waitUntil([&] { return finished_.load(std::memory_order_acquire) == count; }, spin_, [] { std::this_thread::yield(); });
    waitUntil([&] { return claiming_.load() == 0; }, spin_, [] { std::this_thread::yield(); });
    if (failure_) {
        std::exception_ptr failure = failure_;
        failure_ = nullptr;
        std::rethrow_exception(failure);
    }
}

void ThreadTeam::forEach(std::size_t count, PieceBody body, const std::size_t* shareStarts) {
    if (count == 0) return;
    if (runsInPlace()) {
        for (std::size_t k = 0; k < count; ++k) body(k);
        return;
    }
    const auto members = static_cast<std::size_t>(members_);
    const std::uint32_t loop = post(
        body, LoopKind{}, [&](std::size_t m) { return shareStarts ? shareStarts[m] : shareBegin(count, m, members); },
        [&](std::size_t m) { return shareStarts ? shareStarts[m + 1] : shareBegin(count, m + 1, members); });
    runPieces(loop, 0);
    finish(count);
}

void ThreadTeam::forEachInOrder(std::size_t count, PieceBody body, const PieceOrder& order) {
    if (count == 0) return;
    if (runsInPlace()) {
        for (std::size_t k = 0; k < count; ++k) body(k);  // predecessors are lower: this order keeps them
        return;
    }
    if (count > finishedInSize_) {
        // a new array (0: finished in no loop yet); the old one stays for any late reader
        finishedInArrays_.push_back(std::make_unique<std::atomic<std::uint32_t>[]>(count));
        finishedIn_.store(finishedInArrays_.back().get(), std::memory_order_relaxed);
        finishedInSize_ = count;
    }
    const std::uint32_t loop = post(
        body, LoopKind{true, count, order}, [&](std::size_t m) { return std::size_t{order.shareStart[m]}; },
        [&](std::size_t m) { return std::size_t{order.shareStart[m + 1]}; });
    runOrderedPieces(loop, 0, kinds_[loop % 2]);
    finish(count);
}

std::chrono::steady_clock::duration ThreadTeam::sincePost() const {
    const std::chrono::steady_clock::duration posted(postedAt_.load(std::memory_order_relaxed));
    return std::chrono::steady_clock::now().time_since_epoch() - posted;
}

void ThreadTeam::runPiece(std::size_t piece) {
    // the loop cannot end before this piece finishes, so its body is still the one posted
    t_insidePiece = true;  // a loop the piece starts runs in place: it would overwrite this one's claims
    try {
        call_.load(std::memory_order_relaxed)(object_.load(std::memory_order_relaxed), piece);
    } catch (...) {
        keepFailure();
    }
    t_insidePiece = false;
}

std::size_t ThreadTeam::runPieces(std::uint32_t loop, int member) {
    std::size_t ran = 0;
    for (int k = 0; k < members_; ++k) {
        const int owner = (member + k) % members_;  // its own share first, then the next members'
        ShareClaim& share = claims_[static_cast<std::size_t>(owner)];
        std::size_t piece = 0;
        for (;;) {
            // the share's end is the loop's as long as its claim word names the loop (see post)
            const std::size_t end = share.end.load(std::memory_order_acquire);
            // Another's share only once its owner had the spin budget to take it: equal pieces
            // (grain chunks) then stay with their owner, whose cache holds them, and a member that
            // is descheduled still delays the loop by no more than that.
            if (k > 0 && sincePost() < spin_) {
                const std::uint64_t word = share.word.load(std::memory_order_acquire);
                if ((word >> 32) != loop) return ran;
                if ((word & 0xffffffffu) >= end) break;
                relax();
                continue;
            }
            const Claim got = claimPiece(share.word, loop, end, piece);
            if (got == Claim::LoopEnded) return ran;
            if (got == Claim::ShareDone) break;
            runPiece(piece);
            finished_.fetch_add(1, std::memory_order_release);
            ++ran;
        }
    }
    return ran;
}

bool ThreadTeam::ready(std::uint32_t piece, std::uint32_t loop, const PieceOrder& order) const {
    const std::atomic<std::uint32_t>* finishedIn = finishedIn_.load(std::memory_order_relaxed);
    for (std::uint32_t k = order.predecessorStart[piece]; k < order.predecessorStart[piece + 1]; ++k)
        if (finishedIn[order.predecessors[k]].load(std::memory_order_acquire) != loop) return false;
    return true;
}

std::size_t ThreadTeam::runOrderedPieces(std::uint32_t loop, int member, const LoopKind& kind) {
    const PieceOrder& order = kind.order;
    std::size_t ran = 0;
    const auto start = std::chrono::steady_clock::now();
    for (;;) {
        bool left = false, took = false;
        for (int k = 0; k < members_ && !took; ++k) {
            const int owner = (member + k) % members_;  // its own share first, then the next members'
            ShareClaim& share = claims_[static_cast<std::size_t>(owner)];
            // the end before the word, as in runPieces: a word that still names this loop was
            // stored after the end read here (see post)
            const std::size_t end = share.end.load(std::memory_order_acquire);
            std::uint64_t word = share.word.load(std::memory_order_acquire);
            if ((word >> 32) != loop) return ran;  // a later loop is posted
            const auto position = static_cast<std::size_t>(word & 0xffffffffu);
            if (position >= end) continue;
            left = true;
            const std::uint32_t piece = order.sharePieces[position];
            // only a ready piece is taken: a member never waits holding one
            if (piece >= kind.count || !ready(piece, loop, order) ||
                !share.word.compare_exchange_strong(word, word + 1, std::memory_order_acq_rel, std::memory_order_acquire))
                continue;
            runPiece(piece);
            finishedIn_.load(std::memory_order_relaxed)[piece].store(loop, std::memory_order_release);
            finished_.fetch_add(1, std::memory_order_release);
            ++ran;
            took = true;
        }
        if (!left) return ran;
        if (took) continue;
        // every share's next piece waits for one that another member runs; past the spin budget
        // (that member descheduled, say) leave the core to it
        relax();
        if (std::chrono::steady_clock::now() - start > spin_) std::this_thread::yield();
    }
}

void ThreadTeam::serve(int member) {
    std::uint32_t seen = 0;
    bool served = false;
    for (;;) {
        waitUntil([&] { return posted_.load(std::memory_order_acquire) != seen; }, spin_, [&] {
            // the sleeper count and the loop number, both sequentially consistent: either the leader
            // sees this member asleep and wakes it, or the member sees the new loop and does not sleep
            sleepers_.fetch_add(1);
            posted_.wait(seen);
            sleepers_.fetch_sub(1);
        });
        // counted in before the loop's number is read: the leader's finish() of the next loop then
        // waits for this member, so the loop's kind cannot change under it (see kinds_)
        claiming_.fetch_add(1);
        const std::uint32_t now = posted_.load();
        std::size_t ran = 0;
        if (now != c_closed) {
            const LoopKind& kind = kinds_[now % 2];
            ran = kind.ordered ? runOrderedPieces(now, member, kind) : runPieces(now, member);
        }
        claiming_.fetch_sub(1);
        if (now == c_closed) return;
        seen = now;
        if (ran > 0 && !served) {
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
