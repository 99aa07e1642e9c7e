#pragma once
// The two ways work crosses threads through Qt in widgets/ and app/: onto a thread pool, and back
// to an object's thread as a queued call. Each does what Qt's call does; in a ThreadSanitizer
// build it also tells TSan that the two sides are ordered (core/task/tsan_handoff.h): Debian's Qt
// is not built with TSan, and QThreadPool::start and a queued QMetaObject::invokeMethod order the
// threads inside libQt6Core, where TSan does not see it, so without this every closure handed
// across, and every result it carries, is reported as a data race. In other builds they are
// exactly Qt's calls.
#include <QMetaObject>
#include <QObject>
#include <QThreadPool>
#include <functional>
#include <memory>
#include <utility>

#include "core/task/tsan_handoff.h"

namespace tof::widgets {

/// Runs `work` on one of `pool`'s threads (QThreadPool::start).
template <class F>
void startOn(QThreadPool* pool, F&& work) {
  if constexpr (kTsanBuild) {
    auto key = std::make_shared<char>(0);  // this hand-off's own
    tsanHandOver(key.get());
    TsanIgnoredWrites copying;
    pool->start([key, work = std::forward<F>(work)]() mutable {
      tsanTakeOver(key.get());
      work();
    });
  } else {
    pool->start(std::forward<F>(work));
  }
}

/// Calls `f` on `receiver`'s thread when its event loop comes to it, or never if the receiver is
/// destroyed first (QMetaObject::invokeMethod with Qt::QueuedConnection).
template <class F>
void postTo(QObject* receiver, F&& f) {
  if constexpr (kTsanBuild) {
    auto key = std::make_shared<char>(0);
    tsanHandOver(key.get());
    TsanIgnoredWrites copying;
    QMetaObject::invokeMethod(
        receiver,
        [key, f = std::forward<F>(f)]() mutable {
          tsanTakeOver(key.get());
          f();
        },
        Qt::QueuedConnection);
  } else {
    QMetaObject::invokeMethod(receiver, std::forward<F>(f), Qt::QueuedConnection);
  }
}

}  // namespace tof::widgets
