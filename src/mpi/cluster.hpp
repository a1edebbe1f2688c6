#pragma once
// One process or an MPI job, and the dynamic work sharing both run on.
//
// Built with MPI (SDFMARCH_HAVE_MPI, CMake found MPI) the process joins an MPI
// job when an MPI launcher started it (mpirun/mpiexec of Open MPI or MPICH,
// srun); otherwise, and in a build without MPI, it is a job of one rank.
//
// Work sharing (runDynamic): items 0..n-1 are handed out one at a time on
// request. Rank 0 renders too: a worker thread of its own takes items from the
// same counter, while rank 0's main thread answers the other ranks (every MPI
// call is made on that thread: MPI_THREAD_FUNNELED). A rank gets its next item
// when it reports the last one, so a slow item never holds the others back.
// A failed item stops the hand-out; items in flight finish (their files are
// whole), then every rank returns the same outcome and only rank 0 prints.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sdfmarch/types.hpp"

namespace sdfmarch::mpi {

class Cluster {
public:
    // Joins the MPI job when launched by an MPI launcher (see launchedByMpi);
    // the first call decides, later calls return the same object.
    static Cluster& get();
    ~Cluster();
    int rank() const { return rank_; }
    int size() const { return size_; }
    bool mpi() const { return mpi_; }
    bool root() const { return rank_ == 0; }
    // Finalizes MPI (no-op without it); call once, when the command is done.
    void finish();
    // Stops the whole job at once (MPI_Abort, or exit without MPI). For broken
    // invariants only: ordinary failures go through runDynamic's outcome.
    [[noreturn]] void abort(int code);

    // Collectives (identity functions on one rank).
    int broadcastInt(int value) const;                     // rank 0's value on every rank
    std::vector<std::string> gatherText(const std::string& mine) const;  // on rank 0: every rank's text; else empty
    bool allOk(bool mine) const;                           // true on every rank when every rank passed true

private:
    Cluster();
    int rank_ = 0, size_ = 1;
    bool mpi_ = false, finished_ = false;
};

// Environment variables a launcher sets (OMPI_COMM_WORLD_SIZE, PMI_SIZE,
// PMIX_RANK, ...); SDFMARCH_MPI=0 or 1 overrides.
bool launchedByMpi();
// "MPI (Open MPI 4.1.4)" or "no MPI in this build".
std::string mpiDescription();

// What one item came to.
struct ItemResult {
    enum Status : int32_t { Done = 0, Skipped = 1, Failed = 2 };
    Status status = Done;
    double seconds = 0;   // the item's work on its rank (render, and write for a frame)
    RenderStats stats;
    std::string error;    // Failed: what went wrong (rank and item are added by the caller)
    std::vector<uint8_t> payload;  // shipped to rank 0 with the result (empty on rank 0's own items)
};

// Runs on any rank: does item `item`. `onRoot` is true for rank 0's own worker
// thread. Exceptions are caught and reported as Failed.
using WorkFn = std::function<ItemResult(int item, bool onRoot)>;
// Runs on rank 0's main thread, once per item in completion order.
using DoneFn = std::function<void(int item, int rank, ItemResult& result)>;

struct RunOutcome {
    bool ok = true;
    int failedRank = -1, failedItem = -1;
    std::string error;
    double wallSeconds = 0;      // rank 0: first hand-out to last result
    double receiveSeconds = 0;   // rank 0: receiving payloads (waiting for and copying the bytes off the wire)
    uint64_t payloadBytes = 0;   // rank 0: bytes received from other ranks
    std::vector<int> itemsPerRank;  // rank 0: items each rank did
};

// Every rank calls it with the same `items`; the outcome (ok, failed rank and
// item, error) is the same on every rank; the figures are rank 0's.
RunOutcome runDynamic(Cluster& c, int items, const WorkFn& work, const DoneFn& done);

// On rank 0: SIGTERM, SIGINT and SIGHUP (mpirun stopping the job because a
// rank died, or a scheduler cancelling it) print which rank was on which item
// ("rank 1 frame 7") before the signal takes its course. The image writer
// removes its own temp file on those signals (see writeImage).
void installStopReport(const std::string& itemWord);

}  // namespace sdfmarch::mpi
