#include "core/session/project_session.h"

#include <memory>
#include <utility>

#include "core/error/errors.h"
#include "core/project/project_setup.h"

namespace tof::session {

ProjectSession::ProjectSession(project::Project project, project::LabelWriter& writer)
    : project_(std::move(project)), writer_(writer), labels_(project_, writer), models_(forest::ModelHistory::load(project_.folder)) {}

ProjectSession::~ProjectSession() = default;

std::string ProjectSession::addRecording(const std::string& folder) { return tof::project::addRecording(project_, folder); }

void ProjectSession::removeRecording(const std::string& id) { tof::project::removeRecording(project_, id); }

const project::ProjectRecording& ProjectSession::recording(const std::string& id) const {
  std::string ids;
  for (const auto& r : project_.recordings) ids += (ids.empty() ? "" : ", ") + r.id;
  for (const auto& r : project_.recordings)
    if (r.id == id || (id.empty() && project_.recordings.size() == 1)) return r;
  if (project_.recordings.empty()) throw InvalidArgumentError(project_.folder + ": the project has no recordings");
  throw InvalidArgumentError(id.empty() ? "the project has several recordings and none was named (" + ids + ")"
                                        : "the project has no recording '" + id + "' (it has " + ids + ")");
}

void ProjectSession::setClasses(const labels::ClassTable& classes) {
  project_.classes = classes;
  project::saveProject(project_);
}

void ProjectSession::runClassEdit(std::function<project::ClassEdit(const project::Project&, const JobControl&)> edit,
                                  std::function<void(const project::ClassEdit&, std::exception_ptr)> done) {
  auto result = std::make_shared<project::ClassEdit>();
  labels_.writeAll([snapshot = project_, edit = std::move(edit), result] { *result = edit(snapshot, JobControl{}); },
                   [result, done = std::move(done)](std::exception_ptr problem) {
                     if (done) done(*result, problem);
                   });
}

int ProjectSession::addModel(std::shared_ptr<const forest::PixelModel> model, double trainMs, bool live,
                             const std::string& software, std::function<void(std::exception_ptr)> done, std::int64_t nowMs) {
  const forest::ModelHistory::PendingWrite write = models_.add(std::move(model), trainMs, live, software, nowMs);
  // The work and `done` hold no reference to this session: it may be closed before they run.
  auto problem = std::make_shared<std::exception_ptr>();
  writer_.post(
      [write, problem] {
        try {
          write.run();
        } catch (const std::exception&) {
          *problem = std::current_exception();
        }
      },
      [problem, done = std::move(done)] {
        if (done) done(*problem);
      });
  return models_.size() - 1;
}

}  // namespace tof::session
