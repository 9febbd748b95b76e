#include "tstune/parallel/mpi_world.h"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace tstune {
namespace {

const MpiWorld* g_world = nullptr;

// Set by mpirun (Open MPI), by Hydra and Slurm's PMI (MPICH, srun --mpi=pmi2) or by PMIx.
bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

constexpr char kSeparator = '\x1f';

std::string Encode(const MpiWorld::Setup& s) {
  return std::to_string(s.exit_code) + kSeparator + std::to_string(s.threads) + kSeparator + s.fingerprint +
         kSeparator + s.error;
}

MpiWorld::Setup Decode(const std::string& text) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (parts.size() < 3 && std::getline(in, part, kSeparator)) parts.push_back(part);
  std::getline(in, part, '\0');
  parts.push_back(part);
  if (parts.size() != 4) throw std::runtime_error("MPI setup message: malformed");
  MpiWorld::Setup s;
  s.exit_code = std::stoi(parts[0]);
  s.threads = std::stoi(parts[1]);
  s.fingerprint = parts[2];
  s.error = parts[3];
  return s;
}

}  // namespace

std::unique_ptr<MpiWorld> MpiWorld::Start(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return nullptr;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm host;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &host);
  int local_size = 1;
  MPI_Comm_size(host, &local_size);
  MPI_Comm_free(&host);
  int saved_stderr = -1;
  if (rank != 0) {
    std::fflush(stdout);
    std::fflush(stderr);
    saved_stderr = dup(STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
      close(null);
    }
  }
  std::unique_ptr<MpiWorld> world(new MpiWorld(rank, size, local_size, saved_stderr));
  if (provided < MPI_THREAD_SERIALIZED) {
    throw std::runtime_error("the MPI library does not support calls from several threads (MPI_THREAD_SERIALIZED)");
  }
  if (size > 1) g_world = world.get();
  return world;
}

MpiWorld::~MpiWorld() {
  if (g_world == this) g_world = nullptr;
  MPI_Finalize();
  if (saved_stderr_ >= 0) close(saved_stderr_);
}

void MpiWorld::Fatal(const std::string& line) const {
  const std::string text = "tstune (rank " + std::to_string(rank_) + "): " + line + "\n";
  const int fd = saved_stderr_ >= 0 ? saved_stderr_ : STDERR_FILENO;
  if (write(fd, text.data(), text.size()) < 0) return;  // nothing better to do with a lost stderr
}

MpiWorld::Agreement MpiWorld::Agree(const Setup& mine) const {
  const std::string encoded = Encode(mine);
  int length = static_cast<int>(encoded.size());
  std::vector<int> lengths(rank_ == 0 ? size_ : 0);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(lengths.size(), 0);
  for (std::size_t r = 1; r < lengths.size(); ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
  std::string all(rank_ == 0 ? offsets.back() + lengths.back() : 0, '\0');
  MPI_Gatherv(encoded.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  Agreement agreement;
  if (rank_ == 0) {
    std::vector<Setup> setups;
    for (int r = 0; r < size_; ++r) setups.push_back(Decode(all.substr(offsets[r], lengths[r])));
    for (int r = 0; r < size_ && agreement.exit_code == 0; ++r) {
      const Setup& s = setups[r];
      if (s.exit_code != 0) {
        agreement.exit_code = s.exit_code;
        // Rank 0's own error has been printed where it happened.
        if (r != 0) agreement.message = "rank " + std::to_string(r) + ": " + s.error;
      } else if (s.fingerprint != setups[0].fingerprint) {
        agreement.exit_code = 2;
        agreement.message = "rank " + std::to_string(r) + " reads another config or runs another build than rank 0 (" +
                            s.fingerprint + " against " + setups[0].fingerprint +
                            "): every rank must read the same files with the same tstune";
      }
      agreement.threads.push_back(s.threads);
    }
  }
  MPI_Bcast(&agreement.exit_code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return agreement;
}

const MpiWorld* CurrentWorld() { return g_world; }

}  // namespace tstune
