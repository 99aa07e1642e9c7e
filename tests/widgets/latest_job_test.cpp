// LatestJob, the views' "newest job only" background worker (widgets/common/latest_job.h): of
// jobs submitted while one runs only the newest runs next, a result for anything but the newest
// job is never handed back, results arrive on the thread that made the LatestJob, a failing job
// says why, and destroying it while a job runs waits for that job and hands nothing back.
#include <QThread>
#include <QtTest/QtTest>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "tests/support/latch.h"
#include "widgets/common/latest_job.h"

using tof::test::Latch;
using tof::widgets::LatestJob;

namespace {

/// Waits (events processed) until `job` hands back a result, so that anything posted before it
/// has been delivered or dropped by then.
bool drain(LatestJob& job) {
  bool back = false;
  job.submit([] { return 0; }, [&back](int) { back = true; });
  return QTest::qWaitFor([&back] { return back; }, 10000);
}

}  // namespace

class LatestJobTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void newestWins();
  void cancelledResultIsDropped();
  void resultArrivesOnOwnerThread();
  void failureSaysWhy();
  void destructionWhileRunningWaitsAndHandsNothingBack();
};

void LatestJobTest::newestWins() {
  LatestJob job;
  Latch gate(std::chrono::seconds(60));  // a job that holds the worker until released
  std::atomic<int> ranB{0}, ranC{0};
  std::vector<char> delivered;
  job.submit([&gate] { return gate.through([] { return 'A'; }); }, [&delivered](char r) { delivered.push_back(r); });
  QTRY_VERIFY(gate.entered() > 0);
  // While A runs: B waits, then C replaces it.
  job.submit([&ranB] { ++ranB; return 'B'; }, [&delivered](char r) { delivered.push_back(r); });
  job.submit([&ranC] { ++ranC; return 'C'; }, [&delivered](char r) { delivered.push_back(r); });
  QVERIFY(job.pending());
  gate.release();
  QTRY_VERIFY(!delivered.empty());
  QVERIFY(!job.pending());
  QCOMPARE(delivered, std::vector<char>{'C'});  // A's result is stale: C was submitted after it
  QCOMPARE(ranB.load(), 0);                     // B never ran: C came before the worker was free
  QCOMPARE(ranC.load(), 1);
  QVERIFY(drain(job));
  QCOMPARE(delivered, std::vector<char>{'C'});
}

void LatestJobTest::cancelledResultIsDropped() {
  LatestJob job;
  Latch gate(std::chrono::seconds(60));  // a job that holds the worker until released
  bool delivered = false;
  job.submit([&gate] { return gate.through([] { return 1; }); }, [&delivered](int) { delivered = true; });
  QTRY_VERIFY(gate.entered() > 0);
  job.cancel();  // the view now shows something else (a small frame it draws itself)
  QVERIFY(!job.pending());
  gate.release();
  QVERIFY(drain(job));  // the cancelled job's result was posted before this one's
  QVERIFY(!delivered);
}

void LatestJobTest::resultArrivesOnOwnerThread() {
  LatestJob job;
  std::atomic<QThread*> workedOn{nullptr};
  QThread* handedBackOn = nullptr;
  job.submit([&workedOn] { workedOn = QThread::currentThread(); return 42; },
             [&handedBackOn](int r) {
               QCOMPARE(r, 42);
               handedBackOn = QThread::currentThread();
             });
  QTRY_VERIFY(handedBackOn != nullptr);
  QCOMPARE(handedBackOn, QThread::currentThread());
  QVERIFY(workedOn.load() != nullptr);
  QVERIFY(workedOn.load() != QThread::currentThread());
}

void LatestJobTest::failureSaysWhy() {
  LatestJob job;
  QString why;
  bool delivered = false;
  job.submit([]() -> int { throw std::runtime_error("no memory for pyramid level 2 (1920x1080)"); },
             [&delivered](int) { delivered = true; }, [&why](const QString& message) { why = message; });
  QTRY_VERIFY(!why.isEmpty());
  QVERIFY(!delivered);
  QVERIFY(!job.pending());
  QCOMPARE(why, QStringLiteral("no memory for pyramid level 2 (1920x1080)"));
  // It goes on working after a failure.
  QVERIFY(drain(job));
}

void LatestJobTest::destructionWhileRunningWaitsAndHandsNothingBack() {
  auto job = std::make_unique<LatestJob>();
  Latch gate(std::chrono::seconds(60));  // a job that holds the worker until released
  bool delivered = false;
  job->submit(
      [&gate] {
        return gate.through([] {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
          return 1;
        });
      },
      [&delivered](int) { delivered = true; });
  QTRY_VERIFY(gate.entered() > 0);
  // Released from another thread while the destructor waits on the GUI thread.
  std::thread releaser([&gate] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    gate.release();
  });
  job.reset();
  releaser.join();
  QCOMPARE(gate.finished(), 1);  // the destructor waited for the job
  LatestJob other;
  QVERIFY(drain(other));  // anything the gone job posted came before: it was discarded
  QVERIFY(!delivered);
}

QTEST_MAIN(LatestJobTest)
#include "latest_job_test.moc"
