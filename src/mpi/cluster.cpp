#include "cluster.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>

#if SDFMARCH_HAVE_MPI
#include <mpi.h>
#endif

namespace sdfmarch::mpi {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

const char* envOr(const char* name) {
    const char* v = std::getenv(name);
    return v && *v ? v : nullptr;
}

// The job size a launcher announces (0 when none is seen).
int launcherSize() {
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"})
        if (const char* v = envOr(name)) return std::max(1, std::atoi(v));
    if (envOr("PMIX_RANK") || envOr("PMI_RANK")) return 1;
    return 0;
}

// ------------------------------------------------------------ stop report

constexpr int kTableRanks = 4096;
std::atomic<int> gItemOf[kTableRanks];
std::atomic<int> gTableSize{0};
char gItemWord[16] = "item";
constexpr int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP};

// Async-signal-safe: fixed buffers and write(2) only.
void appendText(char* buf, std::size_t& n, std::size_t cap, const char* s) {
    while (*s && n + 1 < cap) buf[n++] = *s++;
}
void appendInt(char* buf, std::size_t& n, std::size_t cap, int v) {
    char d[16];
    int k = 0;
    unsigned u = v < 0 ? unsigned(-(long)v) : unsigned(v);
    do d[k++] = char('0' + u % 10), u /= 10;
    while (u && k < 15);
    if (v < 0 && n + 1 < cap) buf[n++] = '-';
    while (k > 0 && n + 1 < cap) buf[n++] = d[--k];
}

extern "C" void stopReportHandler(int sig) {
    static char buf[8192];
    std::size_t n = 0;
    const std::size_t cap = sizeof buf;
    appendText(buf, n, cap, "error: the job is being stopped by signal ");
    appendInt(buf, n, cap, sig);
    appendText(buf, n, cap, " (a rank died, or the job was cancelled); unfinished, not written:");
    bool any = false;
    const int ranks = gTableSize.load();
    for (int r = 0; r < ranks; ++r) {
        const int item = gItemOf[r].load();
        if (item < 0) continue;
        appendText(buf, n, cap, any ? ", rank " : " rank ");
        appendInt(buf, n, cap, r);
        appendText(buf, n, cap, " ");
        appendText(buf, n, cap, gItemWord);
        appendText(buf, n, cap, " ");
        appendInt(buf, n, cap, item);
        any = true;
    }
    if (!any) appendText(buf, n, cap, " none");
    appendText(buf, n, cap, "\n");
    ssize_t ignored = ::write(STDERR_FILENO, buf, n);
    (void)ignored;
    struct sigaction dfl;
    std::memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    ::sigaction(sig, &dfl, nullptr);
    ::raise(sig);
}

void setItemOf(int rank, int item) {
    if (rank >= 0 && rank < kTableRanks) gItemOf[rank].store(item);
}

// ------------------------------------------------------------ messages

constexpr int kTagReport = 101, kTagPayload = 102, kTagJob = 103, kTagOutcome = 104;
constexpr int32_t kNoMoreWork = -1;

static_assert(std::is_trivially_copyable<RenderStats>::value, "RenderStats travels as bytes");

// A worker's report: ready for work (kind 0) or the result of an item (kind
// 1), followed in the same message by the error text. A payload, if any,
// follows as its own message. Ranks run the same binary, so the layout is shared.
struct ReportHeader {
    int32_t kind = 0;
    int32_t item = -1;
    int32_t status = 0;
    int32_t errorBytes = 0;
    uint64_t payloadBytes = 0;
    double seconds = 0;
    RenderStats stats;
};

struct OutcomeHeader {
    int32_t ok = 1, failedRank = -1, failedItem = -1, errorBytes = 0;
};

#if SDFMARCH_HAVE_MPI
// Waits for a receive by polling with short sleeps: Open MPI's blocking calls
// spin a core, which a rank waiting for its next item must leave to the renderers.
void politeRecv(void* buf, int count, int source, int tag) {
    MPI_Request req;
    MPI_Irecv(buf, count, MPI_BYTE, source, tag, MPI_COMM_WORLD, &req);
    int done = 0;
    auto sleepFor = std::chrono::microseconds(20);
    for (;;) {
        MPI_Test(&req, &done, MPI_STATUS_IGNORE);
        if (done) return;
        std::this_thread::sleep_for(sleepFor);
        if (sleepFor < std::chrono::microseconds(1000)) sleepFor *= 2;
    }
}

void politeProbe(int source, int tag, MPI_Status& st) {
    int flag = 0;
    auto sleepFor = std::chrono::microseconds(20);
    for (;;) {
        MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st);
        if (flag) return;
        std::this_thread::sleep_for(sleepFor);
        if (sleepFor < std::chrono::microseconds(1000)) sleepFor *= 2;
    }
}

int byteCount(std::size_t n) {
    if (n > std::size_t(INT_MAX)) throw std::runtime_error("message of " + std::to_string(n) + " bytes is too large for MPI");
    return int(n);
}

void sendReport(const ReportHeader& h, const std::string& error) {
    std::vector<char> msg(sizeof h + error.size());
    std::memcpy(msg.data(), &h, sizeof h);
    if (!error.empty()) std::memcpy(msg.data() + sizeof h, error.data(), error.size());
    MPI_Send(msg.data(), byteCount(msg.size()), MPI_BYTE, 0, kTagReport, MPI_COMM_WORLD);
}
#endif

ItemResult runGuarded(const WorkFn& work, int item, bool onRoot) {
    try {
        return work(item, onRoot);
    } catch (const std::exception& e) {
        ItemResult r;
        r.status = ItemResult::Failed;
        r.error = e.what();
        return r;
    }
}

}  // namespace

// ------------------------------------------------------------ Cluster

bool launchedByMpi() {
    if (const char* v = envOr("SDFMARCH_MPI")) return std::strcmp(v, "0") != 0;
    return launcherSize() > 0;
}

std::string mpiDescription() {
#if SDFMARCH_HAVE_MPI
    char version[MPI_MAX_LIBRARY_VERSION_STRING];
    int len = 0;
    MPI_Get_library_version(version, &len);
    std::string v(version, std::size_t(len));
    const auto cut = v.find_first_of(",\n");
    return "MPI (" + (cut == std::string::npos ? v : v.substr(0, cut)) + ")";
#else
    return "no MPI in this build";
#endif
}

Cluster::Cluster() {
    if (!launchedByMpi()) return;
#if SDFMARCH_HAVE_MPI
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    mpi_ = true;
    if (provided < MPI_THREAD_FUNNELED) {
        if (rank_ == 0)
            std::fprintf(stderr, "error: the MPI library does not support MPI_THREAD_FUNNELED (threads beside MPI)\n");
        MPI_Abort(MPI_COMM_WORLD, 2);
    }
#else
    const int n = launcherSize();
    if (n > 1)
        throw std::runtime_error("an MPI launcher started " + std::to_string(n) +
                                 " copies of this sdfmarch, which was built without MPI: each would render alone. "
                                 "Rebuild with MPI (Debian: libopenmpi-dev) or run one process");
#endif
}

Cluster::~Cluster() { finish(); }

Cluster& Cluster::get() {
    static Cluster c;
    return c;
}

void Cluster::finish() {
    if (finished_) return;
    finished_ = true;
#if SDFMARCH_HAVE_MPI
    if (mpi_) {
        int fin = 0;
        MPI_Finalized(&fin);
        if (!fin) MPI_Finalize();
    }
#endif
}

void Cluster::abort(int code) {
#if SDFMARCH_HAVE_MPI
    if (mpi_) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
}

int Cluster::broadcastInt(int value) const {
#if SDFMARCH_HAVE_MPI
    if (mpi_) MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
    return value;
}

std::vector<std::string> Cluster::gatherText(const std::string& mine) const {
    if (!mpi_) return {mine};
    std::vector<std::string> all;
#if SDFMARCH_HAVE_MPI
    int len = byteCount(mine.size());
    std::vector<int> lens(rank_ == 0 ? std::size_t(size_) : 0), offs;
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<char> text;
    if (rank_ == 0) {
        offs.resize(std::size_t(size_));
        int total = 0;
        for (int r = 0; r < size_; ++r) offs[std::size_t(r)] = total, total += lens[std::size_t(r)];
        text.resize(std::size_t(total) + 1);
    }
    MPI_Gatherv(mine.data(), len, MPI_CHAR, text.data(), lens.data(), offs.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    if (rank_ == 0)
        for (int r = 0; r < size_; ++r)
            all.emplace_back(text.data() + offs[std::size_t(r)], std::size_t(lens[std::size_t(r)]));
#endif
    return all;
}

bool Cluster::allOk(bool mine) const {
    int v = mine ? 1 : 0;
#if SDFMARCH_HAVE_MPI
    if (mpi_) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
#endif
    return v != 0;
}

// ------------------------------------------------------------ stop report

void installStopReport(const std::string& itemWord) {
    std::snprintf(gItemWord, sizeof gItemWord, "%s", itemWord.c_str());
    const Cluster& c = Cluster::get();
    for (int r = 0; r < kTableRanks; ++r) gItemOf[r].store(-1);
    gTableSize.store(std::min(c.size(), kTableRanks));
    if (!c.root()) return;
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = stopReportHandler;
    // One-shot (it ends the process): the image writer, seeing SA_RESETHAND,
    // puts its temp-file cleanup in front of it while a file is written.
    sa.sa_flags = SA_RESETHAND;
    sigfillset(&sa.sa_mask);
    for (int sig : kStopSignals) ::sigaction(sig, &sa, nullptr);
}

// ------------------------------------------------------------ runDynamic

RunOutcome runDynamic(Cluster& c, int items, const WorkFn& work, const DoneFn& done) {
    RunOutcome out;
    if (!c.root()) {
#if SDFMARCH_HAVE_MPI
        // A worker: ready, then one item at a time until told there is no more.
        ReportHeader ready;
        sendReport(ready, "");
        for (;;) {
            int32_t item = kNoMoreWork;
            politeRecv(&item, sizeof item, 0, kTagJob);
            if (item == kNoMoreWork) break;
            ItemResult r = runGuarded(work, item, false);
            ReportHeader h;
            h.kind = 1;
            h.item = item;
            h.status = r.status;
            h.errorBytes = int32_t(r.error.size());
            h.payloadBytes = r.status == ItemResult::Failed ? 0 : r.payload.size();
            h.seconds = r.seconds;
            h.stats = r.stats;
            sendReport(h, r.error);
            if (h.payloadBytes)
                MPI_Send(r.payload.data(), byteCount(r.payload.size()), MPI_BYTE, 0, kTagPayload, MPI_COMM_WORLD);
        }
        OutcomeHeader oh;
        MPI_Status st;
        politeProbe(0, kTagOutcome, st);
        int n = 0;
        MPI_Get_count(&st, MPI_BYTE, &n);
        std::vector<char> msg(std::size_t(std::max(n, int(sizeof oh))));
        MPI_Recv(msg.data(), n, MPI_BYTE, 0, kTagOutcome, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        std::memcpy(&oh, msg.data(), sizeof oh);
        out.ok = oh.ok != 0;
        out.failedRank = oh.failedRank;
        out.failedItem = oh.failedItem;
        out.error.assign(msg.data() + sizeof oh, std::size_t(oh.errorBytes));
#endif
        return out;
    }

    // Rank 0: a worker thread of its own, and the hand-out on this thread.
    out.itemsPerRank.assign(std::size_t(c.size()), 0);
    std::mutex m;
    std::condition_variable cv;
    int next = 0;
    bool stop = false, localFinished = false;
    std::deque<std::pair<int, ItemResult>> localDone;
    auto take = [&](int rank) -> int {
        std::lock_guard<std::mutex> lock(m);
        if (stop || next >= items) return kNoMoreWork;
        setItemOf(rank, next);
        return next++;
    };
    auto fail = [&](int rank, int item, const std::string& error) {
        if (out.ok) {
            out.ok = false;
            out.failedRank = rank;
            out.failedItem = item;
            out.error = error;
        }
        std::lock_guard<std::mutex> lock(m);
        stop = true;
    };
    auto handle = [&](int rank, int item, ItemResult& r) {
        setItemOf(rank, -1);
        out.itemsPerRank[std::size_t(rank)]++;
        if (r.status == ItemResult::Failed) {
            fail(rank, item, r.error);
            return;
        }
        try {
            done(item, rank, r);
        } catch (const std::exception& e) {
            fail(0, item, e.what());
        }
    };

    const auto t0 = Clock::now();
    std::thread local([&] {
        for (;;) {
            const int item = take(0);
            if (item == kNoMoreWork) break;
            ItemResult r = runGuarded(work, item, true);
            {
                std::lock_guard<std::mutex> lock(m);
                if (r.status == ItemResult::Failed) stop = true;  // before this thread takes another item
                localDone.emplace_back(item, std::move(r));
            }
            cv.notify_one();
        }
        {
            std::lock_guard<std::mutex> lock(m);
            localFinished = true;
        }
        cv.notify_one();
    });

    int remoteActive = c.size() - 1;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(m);
            while (!localDone.empty()) {
                auto d = std::move(localDone.front());
                localDone.pop_front();
                lock.unlock();
                handle(0, d.first, d.second);
                lock.lock();
            }
            if (localFinished && remoteActive == 0) break;
        }
#if SDFMARCH_HAVE_MPI
        if (remoteActive > 0) {
            int flag = 0;
            MPI_Status st;
            MPI_Iprobe(MPI_ANY_SOURCE, kTagReport, MPI_COMM_WORLD, &flag, &st);
            if (flag) {
                const int src = st.MPI_SOURCE;
                int n = 0;
                MPI_Get_count(&st, MPI_BYTE, &n);
                std::vector<char> msg(std::size_t(std::max(n, int(sizeof(ReportHeader)))));
                MPI_Recv(msg.data(), n, MPI_BYTE, src, kTagReport, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                ReportHeader h;
                std::memcpy(&h, msg.data(), sizeof h);
                if (h.kind == 1) {
                    ItemResult r;
                    r.status = ItemResult::Status(h.status);
                    r.seconds = h.seconds;
                    r.stats = h.stats;
                    r.error.assign(msg.data() + sizeof h, std::size_t(h.errorBytes));
                    if (h.payloadBytes) {
                        const auto tr = Clock::now();
                        r.payload.resize(std::size_t(h.payloadBytes));
                        MPI_Recv(r.payload.data(), byteCount(r.payload.size()), MPI_BYTE, src, kTagPayload, MPI_COMM_WORLD,
                                 MPI_STATUS_IGNORE);
                        out.receiveSeconds += since(tr);
                        out.payloadBytes += h.payloadBytes;
                    }
                    handle(src, h.item, r);
                }
                const int32_t job = take(src);
                MPI_Send(&job, sizeof job, MPI_BYTE, src, kTagJob, MPI_COMM_WORLD);
                if (job == kNoMoreWork) --remoteActive;
                continue;
            }
        }
#endif
        std::unique_lock<std::mutex> lock(m);
        cv.wait_for(lock, std::chrono::milliseconds(remoteActive > 0 ? 1 : 100),
                    [&] { return !localDone.empty() || (localFinished && remoteActive == 0); });
    }
    local.join();
    out.wallSeconds = since(t0);

#if SDFMARCH_HAVE_MPI
    if (c.mpi()) {
        OutcomeHeader oh;
        oh.ok = out.ok ? 1 : 0;
        oh.failedRank = out.failedRank;
        oh.failedItem = out.failedItem;
        oh.errorBytes = int32_t(out.error.size());
        std::vector<char> msg(sizeof oh + out.error.size());
        std::memcpy(msg.data(), &oh, sizeof oh);
        if (!out.error.empty()) std::memcpy(msg.data() + sizeof oh, out.error.data(), out.error.size());
        for (int r = 1; r < c.size(); ++r)
            MPI_Send(msg.data(), byteCount(msg.size()), MPI_BYTE, r, kTagOutcome, MPI_COMM_WORLD);
    }
#endif
    return out;
}

}  // namespace sdfmarch::mpi
