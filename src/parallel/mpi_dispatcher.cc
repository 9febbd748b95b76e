// Rank 0's post office and the workers' loop. Only one thread per rank calls MPI after
// the start (the post office's, or the worker's main thread): MPI_THREAD_SERIALIZED.
//
// The unit of work is a group of one case's jobs (GroupJobs, job_dispatcher.h), which a
// thread runs in one RunCaseGroup call. Messages, all MPI_DOUBLE (whole numbers are exact
// in a double up to 2^53):
//   kTagJobs    0 -> w   per group: batch id, case index, job count, then per job: job
//                        index, the law's code and gains
//   kTagResults w -> 0   per group: batch id, job count, then per job: job index, the
//                        packed Metrics
//   kTagStop    0 -> w   empty: return from ServeJobs
// A worker holds at most two groups per thread while the queue is long (one running, one
// waiting, so that it never idles for a round trip) and one per thread near the end of
// the queue, so that the last groups of a batch go to whichever rank is free. The threads
// that poll for messages nap between polls: long naps (2 ms) while their rank's
// simulation threads have work queued, short ones (0.1 ms) while they wait for it, so a
// busy core is rarely woken and an idle one answers at once. Sends are non-blocking (two
// ranks each sending a large message to the other must not wait on each other). The post
// thread also keeps the silence deadline (tstune/parallel/mpi_world.h).
#include <mpi.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <list>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "parallel/metrics_wire.h"
#include "tstune/parallel/mpi_world.h"

namespace tstune {
namespace {

constexpr int kTagJobs = 1;
constexpr int kTagResults = 2;
constexpr int kTagStop = 3;

// Non-blocking sends whose buffers live until MPI is done with them.
class Outbox {
 public:
  void Send(std::vector<double> data, int to, int tag) {
    sends_.push_back({std::move(data), MPI_REQUEST_NULL});
    Pending& p = sends_.back();
    MPI_Isend(p.data.data(), static_cast<int>(p.data.size()), MPI_DOUBLE, to, tag, MPI_COMM_WORLD, &p.request);
  }
  void Reap() {
    for (auto it = sends_.begin(); it != sends_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? sends_.erase(it) : std::next(it);
    }
  }
  void Flush() {
    for (Pending& p : sends_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
    sends_.clear();
  }

 private:
  struct Pending {
    std::vector<double> data;
    MPI_Request request;
  };
  std::list<Pending> sends_;  // a list: a request's address must not move
};

// A message of `tag` from `source` (or any) if one is waiting, received whole.
bool Receive(int source, int tag, std::vector<double>* data, int* from) {
  int waiting = 0;
  MPI_Status status;
  MPI_Iprobe(source, tag, MPI_COMM_WORLD, &waiting, &status);
  if (!waiting) return false;
  int count = 0;
  MPI_Get_count(&status, MPI_DOUBLE, &count);
  data->resize(count);
  MPI_Recv(data->data(), count, MPI_DOUBLE, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = status.MPI_SOURCE;
  return true;
}

// Naps between polls (see the top of the file).
constexpr std::chrono::microseconds kBusyNap{2000};
constexpr std::chrono::microseconds kIdleNap{100};

long WholeNumber(double x) {
  if (!(x >= 0.0) || x != static_cast<double>(static_cast<long>(x))) {
    throw std::runtime_error("MPI message: bad index " + std::to_string(x));
  }
  return static_cast<long>(x);
}

}  // namespace

using Clock = std::chrono::steady_clock;

class MpiDispatcher::PostOffice {
 public:
  PostOffice(const MpiWorld& world, int threads, const std::vector<int>& worker_threads, int case_count,
             double silence_deadline)
      : world_(world),
        case_count_(case_count),
        fixed_deadline_(silence_deadline),
        threads_(worker_threads),
        in_flight_(worker_threads.size(), 0),
        heard_(worker_threads.size(), Clock::now()),
        running_since_(std::max(1, threads), Clock::time_point::max()) {
    if (static_cast<int>(threads_.size()) != world.size()) throw std::logic_error("MpiDispatcher: threads per rank");
    for (int t : threads_) total_threads_ += t;
    for (int t = 0; t < std::max(1, threads); ++t) local_.emplace_back([this, t] { Compute(t); });
    post_ = std::thread([this] { Post(); });
  }

  ~PostOffice() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    work_.notify_all();
    post_wake_.notify_all();
    for (std::thread& t : local_) t.join();
    post_.join();
  }

  std::vector<Metrics> Run(const std::vector<SimulationJob>& jobs, const std::vector<SimulationCase>& cases,
                           const JobProgress& progress) {
    if (static_cast<int>(cases.size()) != case_count_) {
      throw std::logic_error("MpiDispatcher: a batch of other cases than the workers hold");
    }
    for (const SimulationJob& job : jobs) {
      if (job.case_index < 0 || job.case_index >= case_count_) throw std::out_of_range("MpiDispatcher: case index");
    }
    Batch batch{&jobs, &cases, std::vector<Metrics>(jobs.size()), 0, &progress, nullptr, {}};
    std::vector<JobGroup> groups = GroupJobs(jobs, cases, total_threads_);
    std::unique_lock<std::mutex> lock(mutex_);
    const long id = next_batch_++;
    batches_[id] = &batch;
    for (JobGroup& group : groups) queue_.push_back({id, std::move(group)});
    work_.notify_all();
    post_wake_.notify_all();
    batch.done.wait(lock, [&] { return batch.finished == static_cast<long>(jobs.size()); });
    batches_.erase(id);
    if (batch.error) std::rethrow_exception(batch.error);
    return std::move(batch.results);
  }

 private:
  struct Batch {
    const std::vector<SimulationJob>* jobs;
    const std::vector<SimulationCase>* cases;
    std::vector<Metrics> results;
    long finished;
    const JobProgress* progress;
    std::exception_ptr error;
    std::condition_variable done;
  };
  struct QueuedGroup {
    long batch;
    JobGroup group;
  };

  // Called with mutex_ held.
  void Deliver(long id, long job, Metrics metrics, std::exception_ptr error) {
    const auto it = batches_.find(id);
    if (it == batches_.end()) throw std::runtime_error("MPI message: a result for no batch in flight");
    Batch& batch = *it->second;
    if (job >= static_cast<long>(batch.results.size())) throw std::runtime_error("MPI message: job index");
    batch.results[job] = std::move(metrics);
    if (error && !batch.error) batch.error = error;
    ++batch.finished;
    if (*batch.progress) (*batch.progress)(batch.finished);
    if (batch.finished == static_cast<long>(batch.results.size())) batch.done.notify_all();
  }

  // The silence deadline (see MpiDispatcher) [s]. Called with mutex_ held.
  double Deadline(Clock::time_point now) const {
    if (fixed_deadline_ > 0.0) return fixed_deadline_;
    double longest = slowest_;
    for (const Clock::time_point start : running_since_) {
      if (start < now) longest = std::max(longest, std::chrono::duration<double>(now - start).count());
    }
    return std::max(kMinSilence, kSilenceFactor * longest);
  }

  // A worker that holds jobs and has sent nothing for longer than the deadline: the job
  // ends (MPI cannot take its jobs back). Called with mutex_ held.
  void CheckSilence() const {
    const Clock::time_point now = Clock::now();
    for (int w = 1; w < world_.size(); ++w) {
      if (in_flight_[w] == 0) continue;
      const double silent = std::chrono::duration<double>(now - heard_[w]).count();
      const double deadline = Deadline(now);
      if (silent <= deadline) continue;
      char line[320];
      std::snprintf(line, sizeof line,
                    "rank %d has sent nothing for %.0f s while holding %d group(s) of jobs (deadline %.0f s; "
                    "TSTUNE_MPI_DEADLINE sets it): ending the job; every finished evaluation is on record",
                    w, silent, in_flight_[w], deadline);
      world_.Fatal(line);
      MPI_Abort(MPI_COMM_WORLD, 5);
    }
  }

  // Rank 0's own simulation threads; they time their jobs for the silence deadline.
  void Compute(int thread) {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      work_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      const QueuedGroup q = std::move(queue_.front());
      queue_.pop_front();
      const Batch& batch = *batches_.at(q.batch);
      std::vector<Gains> gains;
      for (long j : q.group.jobs) gains.push_back((*batch.jobs)[j].gains);
      const SimulationCase& c = (*batch.cases)[q.group.case_index];
      const Clock::time_point start = Clock::now();
      running_since_[thread] = start;
      lock.unlock();
      std::vector<Metrics> metrics(gains.size());
      std::exception_ptr error;
      try {
        metrics = RunCaseGroup(c, gains);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      running_since_[thread] = Clock::time_point::max();
      slowest_ = std::max(slowest_, std::chrono::duration<double>(Clock::now() - start).count());
      for (std::size_t k = 0; k < q.group.jobs.size(); ++k)
        Deliver(q.batch, q.group.jobs[k], std::move(metrics[k]), error);
    }
  }

  // Groups worker w may be sent now: up to two per thread while the queue holds more than
  // every rank can start at once, one per thread after. Called with mutex_ held.
  int Room(int w) const {
    const int limit = static_cast<long>(queue_.size()) > total_threads_ ? 2 * threads_[w] : threads_[w];
    return std::max(0, limit - in_flight_[w]);
  }

  // The one thread that talks to the workers.
  void Post() {
    try {
      Outbox outbox;
      std::vector<double> message;
      while (true) {
        int from = 0;
        while (Receive(MPI_ANY_SOURCE, kTagResults, &message, &from)) {
          std::size_t at = 0;
          std::lock_guard<std::mutex> lock(mutex_);
          heard_[from] = Clock::now();
          while (at < message.size()) {
            if (at + 2 > message.size()) throw std::runtime_error("MPI message: results of the wrong size");
            const long id = WholeNumber(message[at++]);
            const long count = WholeNumber(message[at++]);
            for (long k = 0; k < count; ++k) {
              if (at >= message.size()) throw std::runtime_error("MPI message: results of the wrong size");
              const long job = WholeNumber(message[at++]);
              Deliver(id, job, UnpackMetrics(message, &at), nullptr);
            }
            --in_flight_[from];
          }
        }
        std::unique_lock<std::mutex> lock(mutex_);
        for (int w = 1; w < world_.size() && !queue_.empty(); ++w) {
          int room = Room(w);
          if (room == 0) continue;
          if (in_flight_[w] == 0) heard_[w] = Clock::now();  // its silence counts from its first job
          message.clear();
          for (; room > 0 && !queue_.empty(); --room, ++in_flight_[w]) {
            const QueuedGroup q = std::move(queue_.front());
            queue_.pop_front();
            const std::vector<SimulationJob>& jobs = *batches_.at(q.batch)->jobs;
            message.push_back(static_cast<double>(q.batch));
            message.push_back(static_cast<double>(q.group.case_index));
            message.push_back(static_cast<double>(q.group.jobs.size()));
            for (long j : q.group.jobs) {
              message.push_back(static_cast<double>(j));
              PackGains(jobs[j].gains, &message);
            }
          }
          outbox.Send(message, w, kTagJobs);
        }
        if (stopping_ && batches_.empty()) {
          lock.unlock();
          for (int w = 1; w < world_.size(); ++w) outbox.Send({}, w, kTagStop);
          outbox.Flush();
          return;
        }
        outbox.Reap();
        CheckSilence();
        // A long queue: every worker holds a job in reserve and rank 0's threads are busy,
        // a long nap does; near the end a worker may be waiting for its next job.
        post_wake_.wait_for(lock, static_cast<long>(queue_.size()) > total_threads_ ? kBusyNap : kIdleNap);
      }
    } catch (const std::exception& e) {
      world_.Fatal(std::string("internal error in the job dispatcher: ") + e.what());
      MPI_Abort(MPI_COMM_WORLD, 3);
    }
  }

  const MpiWorld& world_;
  const int case_count_;
  const double fixed_deadline_;  // [s]; 0: from the jobs' times
  std::mutex mutex_;
  std::condition_variable work_;       // rank 0's simulation threads wait on it
  std::condition_variable post_wake_;  // the post thread naps on it; a new batch wakes it
  std::deque<QueuedGroup> queue_;
  std::map<long, Batch*> batches_;
  long next_batch_ = 0;
  bool stopping_ = false;
  std::vector<int> threads_;                      // per rank
  std::vector<int> in_flight_;                    // per rank: groups sent, not yet returned (rank 0: unused)
  std::vector<Clock::time_point> heard_;          // per rank: its last results, or its first job since idle
  std::vector<Clock::time_point> running_since_;  // per local thread: its job's start (max: idle)
  double slowest_ = 0.0;                          // [s] the longest job rank 0 has finished
  int total_threads_ = 0;
  std::vector<std::thread> local_;
  std::thread post_;
};

MpiDispatcher::MpiDispatcher(const MpiWorld& world, int threads, const std::vector<int>& worker_threads, int case_count,
                             double silence_deadline)
    : office_(std::make_unique<PostOffice>(world, threads, worker_threads, case_count, silence_deadline)) {}

MpiDispatcher::~MpiDispatcher() = default;

std::vector<Metrics> MpiDispatcher::Run(const std::vector<SimulationJob>& jobs,
                                        const std::vector<SimulationCase>& cases, const JobProgress& progress) const {
  return office_->Run(jobs, cases, progress);
}

void ServeJobs(const MpiWorld& world, const std::vector<SimulationCase>& cases, int threads) {
  struct Group {
    double batch;
    int case_index;
    std::vector<double> indices;
    std::vector<Gains> gains;
  };
  std::mutex mutex;
  std::condition_variable work;      // the simulation threads wait on it for jobs
  std::condition_variable finished;  // the main thread naps on it; a finished job wakes it
  std::deque<Group> queue;
  std::vector<double> results;  // finished groups not yet sent, in the kTagResults layout
  bool stopping = false;
  auto compute = [&] {
    std::vector<double> packed;
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      work.wait(lock, [&] { return stopping || !queue.empty(); });
      if (queue.empty()) return;
      const Group group = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      packed = {group.batch, static_cast<double>(group.indices.size())};
      try {
        const std::vector<Metrics> metrics = RunCaseGroup(cases[group.case_index], group.gains);
        for (std::size_t k = 0; k < metrics.size(); ++k) {
          packed.push_back(group.indices[k]);
          PackMetrics(metrics[k], &packed);
        }
      } catch (const std::exception& e) {
        world.Fatal(std::string("a simulation failed: ") + e.what());
        MPI_Abort(MPI_COMM_WORLD, 3);
      }
      lock.lock();
      results.insert(results.end(), packed.begin(), packed.end());
      finished.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(compute);
  try {
    Outbox outbox;
    std::vector<double> message;
    while (true) {
      if (Receive(0, kTagStop, &message, nullptr)) break;
      while (Receive(0, kTagJobs, &message, nullptr)) {
        std::lock_guard<std::mutex> lock(mutex);
        for (std::size_t at = 0; at < message.size();) {
          if (at + 3 > message.size()) throw std::runtime_error("MPI message: jobs of the wrong size");
          Group group;
          group.batch = message[at++];
          const long case_index = WholeNumber(message[at++]);
          if (case_index >= static_cast<long>(cases.size())) throw std::runtime_error("MPI message: case index");
          group.case_index = static_cast<int>(case_index);
          const long count = WholeNumber(message[at++]);
          if (count < 1 || count > static_cast<long>(message.size()))
            throw std::runtime_error("MPI message: job count");
          for (long k = 0; k < count; ++k) {
            if (at >= message.size()) throw std::runtime_error("MPI message: jobs of the wrong size");
            group.indices.push_back(message[at++]);
            group.gains.push_back(UnpackGains(message, &at));  // throws when the message ends early
          }
          queue.push_back(std::move(group));
        }
        work.notify_all();
      }
      std::unique_lock<std::mutex> lock(mutex);
      if (!results.empty()) {
        outbox.Send(std::move(results), 0, kTagResults);
        results.clear();
      }
      outbox.Reap();
      // Jobs queued here: the next ones are not needed soon, a long nap does.
      finished.wait_for(lock, queue.empty() ? kIdleNap : kBusyNap, [&] { return !results.empty(); });
    }
    outbox.Flush();
  } catch (const std::exception& e) {
    world.Fatal(std::string("internal error serving jobs: ") + e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    stopping = true;
  }
  work.notify_all();
  for (std::thread& t : pool) t.join();
}

}  // namespace tstune
