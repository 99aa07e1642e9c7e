#include "widgets/common/latest_job.h"

#include <QThreadPool>
#include <exception>

#include "widgets/common/thread_handoff.h"

namespace tof::widgets {

LatestJob::LatestJob() : pool_(std::make_unique<QThreadPool>()), receiver_(std::make_unique<QObject>()) {
  pool_->setMaxThreadCount(1);
}

LatestJob::~LatestJob() {
  pool_->clear();
  pool_->waitForDone();  // the running job may still post its result: receiver_ goes after it, with the post
}

void LatestJob::cancel() {
  ++generation_;
  pending_ = false;
  pool_->clear();
}

void LatestJob::submitErased(std::function<std::function<void()>()> job, std::function<void(const QString&)> onFailed) {
  const int generation = ++generation_;
  pending_ = true;
  pool_->clear();  // an older job not started yet: its result would be dropped anyway
  QObject* receiver = receiver_.get();
  startOn(pool_.get(), [this, receiver, generation, job = std::move(job), onFailed = std::move(onFailed)]() mutable {
    std::function<void()> deliver;
    QString failure;
    try {
      deliver = job();
    } catch (const std::exception& e) {
      failure = QString::fromLocal8Bit(e.what());
    } catch (...) {
      failure = QStringLiteral("unknown error");
    }
    postTo(receiver, [this, generation, deliver = std::move(deliver), failure, onFailed = std::move(onFailed)] {
      if (generation != generation_) return;  // a later submit or cancel came first
      pending_ = false;
      if (deliver)
        deliver();
      else if (onFailed)
        onFailed(failure);
    });
  });
}

}  // namespace tof::widgets
