#pragma once
// One thread that writes the project's files (label images, kept models) in the order they were
// asked for, off the GUI thread. flush() waits until everything asked for so far is on disk.
#include <QThreadPool>
#include <functional>

namespace tof::workbench {

class OrderedWriter : public QObject {
 public:
  explicit OrderedWriter(QObject* parent = nullptr) : QObject(parent), pool_(new QThreadPool(this)) { pool_->setMaxThreadCount(1); }
  ~OrderedWriter() override { flush(); }
  void post(std::function<void()> write) { pool_->start(std::move(write)); }
  void flush() { pool_->waitForDone(); }

 private:
  QThreadPool* pool_;
};

}  // namespace tof::workbench
