// The in-order parallel path's thread team (engine/thread_team.hpp): every piece of every
// loop runs exactly once, whichever member takes it; a piece's exception reaches the leader; members
// that slept past the spin budget wake for the next loop.
#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <omp.h>

#include "engine/thread_team.hpp"

namespace {

// Runs `loops` loops of `pieces` pieces each on a team of `threads`; counts how often each ran.
// Each piece busy-waits `work`; after each loop the leader pauses `pause`.
std::vector<int> piecesRun(int threads, int loops, std::size_t pieces, std::chrono::nanoseconds spin,
                           std::chrono::microseconds work, std::chrono::microseconds pause, int& members) {
    omp_set_num_threads(threads);
    std::vector<std::atomic<int>> runs(static_cast<std::size_t>(loops) * pieces);
    dem2d::ThreadTeam team(spin);
    team.lead([&] {
        for (int loop = 0; loop < loops; ++loop) {
            auto body = [&](std::size_t k) {
                runs[static_cast<std::size_t>(loop) * pieces + k].fetch_add(1);
                // some work, so that a second member gets to claim some of it
                const auto until = std::chrono::steady_clock::now() + work;
                while (std::chrono::steady_clock::now() < until) {
                }
            };
            team.forEach(pieces, dem2d::PieceBody(body));
            if (pause.count() > 0) std::this_thread::sleep_for(pause);  // past the spin: members sleep
        }
    });
    members = team.membersSeen();
    std::vector<int> out;
    for (const auto& r : runs) out.push_back(r.load());
    return out;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("the thread team runs every piece of every loop exactly once") {
        const int threads = std::max(2, omp_get_max_threads());
        for (const auto& [loops, pieces] : {std::pair{1000, std::size_t{3}}, std::pair{100, std::size_t{64}}}) {
            int members = 0;
            const std::vector<int> runs =
                piecesRun(threads, loops, pieces, dem2d::ThreadTeam::c_defaultSpin, std::chrono::microseconds(10), {}, members);
            const std::size_t pieceCount = pieces;  // CAPTURE cannot take a structured binding (clang 14)
            CAPTURE(pieceCount);
            CHECK(std::count(runs.begin(), runs.end(), 1) == static_cast<long>(runs.size()));
            // 10 us pieces, thousands of them: a second member takes some (a wrong claim word, or a
            // member that never wakes, would leave the leader alone: still correct, but no team;
            // the member has ~60 ms to be scheduled, many time slices of a loaded machine)
            CHECK(members >= 2);
            CHECK(members <= threads);
        }
        omp_set_num_threads(threads);
    }

    TEST_CASE("members that sleep between loops wake for the next one") {
        // no spin: every wait of a member is a sleep on the loop number, and every loop a wake-up.
        // Each loop has two pieces that each wait (up to 2 s) for the other to start: they end at
        // once only on two threads, so the leader alone (no member woke) would run them one after
        // the other, 2 s apart, on one thread. 2 s, not microseconds: a loaded machine may take
        // time slices to run a woken thread.
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::ThreadTeam team(std::chrono::nanoseconds(0));
        int twoThreads = 0;
        team.lead([&] {
            for (int loop = 0; loop < 20; ++loop) {
                std::atomic<bool> started[2] = {false, false};
                std::thread::id ranOn[2];
                auto body = [&](std::size_t k) {
                    ranOn[k] = std::this_thread::get_id();
                    started[k] = true;
                    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
                    while (!started[1 - k] && std::chrono::steady_clock::now() < until) std::this_thread::yield();
                };
                team.forEach(2, dem2d::PieceBody(body));
                twoThreads += ranOn[0] != ranOn[1] ? 1 : 0;
                std::this_thread::sleep_for(std::chrono::microseconds(200));  // the members fall asleep
            }
        });
        CHECK(twoThreads == 20);
    }

    TEST_CASE("uneven shares still run every piece once: members take from the others' shares") {
        // member 0 (the leader) owns every piece, the others none: they can only take the leader's
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        constexpr std::size_t pieces = 40;
        std::vector<std::atomic<int>> runs(pieces);
        std::vector<std::size_t> starts(static_cast<std::size_t>(threads) + 1, pieces);
        starts[0] = 0;
        dem2d::ThreadTeam team;
        std::atomic<int> notLeader{0};
        const auto leaderThread = std::this_thread::get_id();
        team.lead([&] {
            REQUIRE(team.members() == threads);
            for (int loop = 0; loop < 100; ++loop) {
                auto body = [&](std::size_t k) {
                    if (loop == 99) runs[k].fetch_add(1);
                    if (std::this_thread::get_id() != leaderThread) notLeader.fetch_add(1);
                    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(5);
                    while (std::chrono::steady_clock::now() < until) {
                    }
                };
                team.forEach(pieces, dem2d::PieceBody(body), starts.data());
            }
        });
        for (const auto& r : runs) CHECK(r.load() == 1);
        CHECK(notLeader.load() > 0);  // the others took pieces of the leader's share
    }

    TEST_CASE("ordered loops start a piece only after its predecessors and run every piece once") {
        // a random order (each piece after up to 3 lower pieces), the shares dealt round-robin, and a
        // chain (each piece after the one before) whose shares alternate: every piece's start is
        // checked against its predecessors' ends, 200 loops each
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        constexpr std::uint32_t pieces = 64;
        for (const bool chain : {false, true}) {
            std::vector<std::uint32_t> start{0}, preds;
            std::uint64_t state = 12345;
            for (std::uint32_t k = 0; k < pieces; ++k) {
                if (chain && k > 0) preds.push_back(k - 1);
                for (int e = 0; !chain && k > 0 && e < 3; ++e) {
                    state = state * 6364136223846793005ull + 1442695040888963407ull;
                    preds.push_back(static_cast<std::uint32_t>((state >> 33) % k));
                }
                start.push_back(static_cast<std::uint32_t>(preds.size()));
            }
            dem2d::ThreadTeam team;
            bool orderKept = true;
            std::vector<std::atomic<int>> runs(pieces);
            team.lead([&] {
                const auto members = static_cast<std::uint32_t>(team.members());
                std::vector<std::uint32_t> shareStart{0}, sharePieces;
                for (std::uint32_t m = 0; m < members; ++m) {
                    for (std::uint32_t k = m; k < pieces; k += members) sharePieces.push_back(k);
                    shareStart.push_back(static_cast<std::uint32_t>(sharePieces.size()));
                }
                const dem2d::PieceOrder order{start.data(), preds.data(), shareStart.data(), sharePieces.data()};
                for (int loop = 0; loop < 200; ++loop) {
                    std::vector<std::atomic<bool>> done(pieces);
                    std::atomic<bool> kept{true};
                    auto body = [&](std::size_t k) {
                        for (std::uint32_t p = start[k]; p < start[k + 1]; ++p)
                            if (!done[preds[p]].load()) kept = false;
                        if (loop == 0) runs[k].fetch_add(1);
                        done[k] = true;
                    };
                    team.forEachInOrder(pieces, dem2d::PieceBody(body), order);
                    for (const auto& d : done) kept = kept && d.load();
                    orderKept = orderKept && kept;
                }
            });
            CAPTURE(chain);
            CHECK(orderKept);
            for (const auto& r : runs) CHECK(r.load() == 1);
        }
    }

    TEST_CASE("a loop outside a region or from inside a piece runs in place and a team may lead twice") {
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::ThreadTeam team;
        std::vector<int> order;
        auto record = [&](std::size_t k) { order.push_back(static_cast<int>(k)); };
        team.forEach(3, dem2d::PieceBody(record));  // no region: in order, on this thread
        CHECK(order == std::vector<int>{0, 1, 2});
        CHECK(team.members() == 1);
        // a chain of 8 pieces (each after the one before), one loop in each of two regions: both
        // loops are number 1, so the first region's finish stamps must not count in the second
        constexpr std::uint32_t pieces = 8;
        std::vector<std::uint32_t> start{0}, preds;
        for (std::uint32_t k = 0; k < pieces; ++k) {
            if (k > 0) preds.push_back(k - 1);
            start.push_back(static_cast<std::uint32_t>(preds.size()));
        }
        for (int region = 0; region < 2; ++region) {
            std::atomic<int> nestedRuns{0};
            std::atomic<bool> chainKept{true};
            team.lead([&] {
                std::vector<std::uint32_t> shareStart(static_cast<std::size_t>(team.members()) + 1, pieces), sharePieces;
                for (std::uint32_t k = 0; k < pieces; ++k) sharePieces.push_back(k);
                // every piece in the last member's share, so the others can only take them from it
                std::fill(shareStart.begin(), shareStart.end() - 1, 0);
                const dem2d::PieceOrder chain{start.data(), preds.data(), shareStart.data(), sharePieces.data()};
                for (int loop = 0; loop < 1; ++loop) {
                    std::vector<std::atomic<bool>> done(pieces);
                    auto body = [&](std::size_t k) {
                        if (k > 0 && !done[k - 1].load()) chainKept = false;
                        auto inner = [&](std::size_t) { nestedRuns.fetch_add(1); };
                        team.forEach(2, dem2d::PieceBody(inner));  // from inside a piece: in place
                        // long enough for another member to claim the next piece too early, if it could
                        const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
                        while (std::chrono::steady_clock::now() < until) {
                        }
                        done[k] = true;
                    };
                    team.forEachInOrder(pieces, dem2d::PieceBody(body), chain);
                }
            });
            CAPTURE(region);
            CHECK(chainKept.load());
            CHECK(nestedRuns.load() == 2 * static_cast<int>(pieces));
        }
    }

    TEST_CASE("an exception thrown by a piece reaches the leader and the team still closes") {
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::ThreadTeam team;
        std::atomic<int> after{0};
        bool caught = false;
        try {
            team.lead([&] {
                auto failing = [&](std::size_t k) {
                    if (k == 5) throw std::runtime_error("piece 5");
                };
                try {
                    team.forEach(8, dem2d::PieceBody(failing));
                } catch (const std::runtime_error& e) {
                    caught = std::string(e.what()) == "piece 5";
                }
                auto counting = [&](std::size_t) { after.fetch_add(1); };
                team.forEach(10, dem2d::PieceBody(counting));  // the team goes on after a failure
                throw std::logic_error("leader");
            });
        } catch (const std::logic_error& e) {
            CHECK(std::string(e.what()) == "leader");
        }
        CHECK(caught);
        CHECK(after.load() == 10);
    }
}

// Not a check of the team: a check of the checker. The tsan preset must report this body's
// unsynchronised writes to one counter from two members (ctest determinism.tsan-sees-a-race
// passes only on ThreadSanitizer's report); elsewhere it is skipped.
TEST_SUITE("determinism") {
    TEST_CASE("probe for ThreadSanitizer: pieces that race on one counter" * doctest::skip()) {
        omp_set_num_threads(2);
        long shared = 0;
        dem2d::ThreadTeam team;
        team.lead([&] {
            auto body = [&](std::size_t) {
                shared = shared + 1;  // the race, on purpose
                // long enough pieces that the second member surely takes some, on a loaded machine too
                const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
                while (std::chrono::steady_clock::now() < until) {
                }
            };
            team.forEach(256, dem2d::PieceBody(body));
        });
        CHECK(shared > 0);
    }
}
