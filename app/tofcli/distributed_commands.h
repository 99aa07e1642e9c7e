#pragma once
// tofcli train, predict and evaluate --mpi (issue 25): the same commands over the processes an
// MPI launcher started (mpirun -np N, srun), frames split across them by contiguous blocks.
#include <string>
#include <vector>

#include "core/forest/model_file.h"

namespace tofcli {

/// SOURCE_DATE_EPOCH (reproducible-builds.org), when set: the model records that time as
/// created and no wall-clock figure (trainingSeconds 0), so that two trainings on the same data
/// with the same settings write the same bytes, whatever the process count.
void applySourceDateEpoch(tof::forest::Provenance& p);

struct TrainRequest {
  std::vector<std::string> inputs, classes;
  std::string out, frames, card;
  tof::forest::TrainingSettings settings;
  int holdoutEvery = 0;
  bool quiet = false;
  /// Groups of processes, each reading all the frames and growing a share of the trees.
  int treeGroups = 1;
  /// allreduce, reduce-scatter or per-node (distributed::BatchMode).
  std::string collectives = "allreduce";
};
/// tofcli train --mpi: writes the model (rank 0) the single-process command writes.
void trainMpi(const TrainRequest& r);

struct EvaluateRequest {
  std::string model, frames, json, csv;
  std::vector<std::string> inputs;
  bool quiet = false;
};
/// tofcli evaluate --mpi: the confusion matrix of the frames of all ranks, summed exactly.
void evaluateMpi(const EvaluateRequest& r);

struct PredictRequest {
  std::string model, recording, out, frames;
  bool posteriors = true, overwrite = false, quiet = false;
};
/// tofcli predict --mpi: each rank segments its block of the frames into one staging folder,
/// which rank 0 moves into place once every rank has finished.
void predictMpi(const PredictRequest& r);

}  // namespace tofcli
