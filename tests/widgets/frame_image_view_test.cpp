// FrameImageView: the image fitted to the widget with pixel centres where imageToWidget says,
// drawn unblurred; the wheel zooms about the cursor; in paint mode a left drag is a stroke of
// image pixels, a middle drag or Space pans; hover reports the pixel or (-1, -1); zoomed out, a
// fine pattern shows as its average, not aliased.
#include <QSignalSpy>
#include <cmath>
#include <QtTest/QtTest>

#include "tests/widgets/widget_test_support.h"
#include "widgets/views/frame_image_view.h"

using tof::widgets::FrameImageView;
using tof::widgets::test::sendMouse;
using tof::widgets::test::sendWheel;

namespace {

/// 100 x 50: the left half red, the right half blue, pixel (0, 0) white.
QImage halves() {
  QImage img(100, 50, QImage::Format_RGB32);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) img.setPixelColor(x, y, x < 50 ? QColor(255, 0, 0) : QColor(0, 0, 255));
  img.setPixelColor(0, 0, Qt::white);
  return img;
}

/// A 400 x 400 view of halves(): 4 widget pixels per image pixel, the image in rows 100..299.
void fitted(FrameImageView& v) {
  v.resize(400, 400);
  v.setImage(halves());
}

}  // namespace

class FrameImageViewTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void fittedImageMapsPixelCentres() {
    FrameImageView v;
    fitted(v);
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));
    QCOMPARE(v.imageToWidget(QPointF(99, 49)), QPointF(398, 298));
    QCOMPARE(v.widgetToImage(QPointF(0, 100)), QPoint(0, 0));
    QCOMPARE(v.widgetToImage(QPointF(3.9, 103.9)), QPoint(0, 0));
    QCOMPARE(v.widgetToImage(QPointF(4, 104)), QPoint(1, 1));
    QCOMPARE(v.widgetToImage(QPointF(399, 299)), QPoint(99, 49));
    QCOMPARE(v.widgetToImage(QPointF(200, 50)), QPoint(50, -13));  // above the image: outside
    for (const QPoint p : {QPoint(0, 0), QPoint(37, 11), QPoint(99, 49)})
      QCOMPARE(v.widgetToImage(v.imageToWidget(QPointF(p))), p);
  }

  void drawsEachPixelWhereItMapsWithoutBlur() {
    FrameImageView v;
    fitted(v);
    const QImage shown = v.grab().toImage();
    auto at = [&](QPoint pixel) { return shown.pixelColor(v.imageToWidget(QPointF(pixel)).toPoint()); };
    QCOMPARE(at(QPoint(0, 0)), QColor(Qt::white));
    QCOMPARE(at(QPoint(1, 0)), QColor(255, 0, 0));
    QCOMPARE(at(QPoint(49, 20)), QColor(255, 0, 0));
    QCOMPARE(at(QPoint(50, 20)), QColor(0, 0, 255));  // the edge stays sharp when magnified
    QCOMPARE(shown.pixelColor(200, 50), QColor(24, 26, 30));  // outside the image: the background
  }

  void wheelZoomsAboutTheCursorAndDoubleClickFits() {
    FrameImageView v;
    fitted(v);
    const QPointF cursor(120, 150);
    const QPoint under = v.widgetToImage(cursor);
    const QPointF before = v.imageToWidget(QPointF(under));
    sendWheel(&v, cursor, 120);
    QVERIFY(v.zoom() > 1.1);
    QCOMPARE(v.widgetToImage(cursor), under);
    // The pixel under the cursor stays there within the zoom's rounding; others move away.
    QVERIFY(QLineF(v.imageToWidget(QPointF(under)), before).length() < 4 * v.zoom());
    QVERIFY(QLineF(v.imageToWidget(QPointF(90, 40)), QPointF(362, 262)).length() > 20);
    for (int i = 0; i < 100; ++i) sendWheel(&v, cursor, 120);
    QCOMPARE(v.zoom(), 64.0);  // the most
    for (int i = 0; i < 200; ++i) sendWheel(&v, cursor, -120);
    QCOMPARE(v.zoom(), 0.25);  // the least
    sendMouse(&v, QEvent::MouseButtonDblClick, QPointF(200, 200));
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));
  }

  void paintModeStrokesEmitImagePixels() {
    FrameImageView v;
    fitted(v);
    v.setPaintMode(true);
    QVERIFY(v.paintMode());
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    QSignalSpy finished(&v, &FrameImageView::strokeFinished);
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(10, 5)));
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(11, 5)));
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(20, 30)));
    sendMouse(&v, QEvent::MouseButtonRelease, v.imageToWidget(QPointF(20, 30)), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(points.count(), 3);
    QCOMPARE(points[0][0].toPoint(), QPoint(10, 5));
    QCOMPARE(points[0][1].toBool(), true);  // a new stroke
    QCOMPARE(points[1][0].toPoint(), QPoint(11, 5));
    QCOMPARE(points[1][1].toBool(), false);
    QCOMPARE(points[2][0].toPoint(), QPoint(20, 30));
    QCOMPARE(finished.count(), 1);
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(2, 102));  // painting does not pan
    // A second stroke starts anew.
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(60, 40)));
    QCOMPARE(points.last()[0].toPoint(), QPoint(60, 40));
    QCOMPARE(points.last()[1].toBool(), true);
    sendMouse(&v, QEvent::MouseButtonRelease, v.imageToWidget(QPointF(60, 40)), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(finished.count(), 2);
  }

  void middleButtonAndSpacePanInPaintMode() {
    FrameImageView v;
    fitted(v);
    v.setPaintMode(true);
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200), Qt::MiddleButton, Qt::MiddleButton);
    sendMouse(&v, QEvent::MouseMove, QPointF(240, 180), Qt::NoButton, Qt::MiddleButton);
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(240, 180), Qt::MiddleButton, Qt::NoButton);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(42, 82));  // moved with the mouse
    QTest::keyPress(&v, Qt::Key_Space);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200));
    sendMouse(&v, QEvent::MouseMove, QPointF(180, 200));
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(180, 200), Qt::LeftButton, Qt::NoButton);
    QTest::keyRelease(&v, Qt::Key_Space);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(22, 82));
    // Space released: the left button paints again.
    sendMouse(&v, QEvent::MouseButtonPress, v.imageToWidget(QPointF(5, 5)));
    QCOMPARE(points.count(), 1);
    QCOMPARE(points[0][0].toPoint(), QPoint(5, 5));
  }

  void leftDragPansOutsidePaintMode() {
    FrameImageView v;
    fitted(v);
    QSignalSpy points(&v, &FrameImageView::strokePoint);
    sendMouse(&v, QEvent::MouseButtonPress, QPointF(200, 200));
    sendMouse(&v, QEvent::MouseMove, QPointF(190, 230));
    sendMouse(&v, QEvent::MouseButtonRelease, QPointF(190, 230), Qt::LeftButton, Qt::NoButton);
    QCOMPARE(points.count(), 0);
    QCOMPARE(v.imageToWidget(QPointF(0, 0)), QPointF(-8, 132));
  }

  void hoverReportsThePixelOrNone() {
    FrameImageView v;
    fitted(v);
    QSignalSpy hovered(&v, &FrameImageView::pixelHovered);
    sendMouse(&v, QEvent::MouseMove, v.imageToWidget(QPointF(42, 7)), Qt::NoButton, Qt::NoButton);
    sendMouse(&v, QEvent::MouseMove, QPointF(200, 20), Qt::NoButton, Qt::NoButton);  // above the image
    QCOMPARE(hovered.count(), 2);
    QCOMPARE(hovered[0][0].toPoint(), QPoint(42, 7));
    QCOMPARE(hovered[1][0].toPoint(), QPoint(-1, -1));
  }

  void zoomedOutAFinePatternShowsAsItsAverage() {
    // 1600 x 1200 of one-pixel black and white stripes, fitted into 400 x 300 (a quarter size, as
    // a 4K colour image in the 2D view): each drawn pixel covers four stripes, so grey (127.5) is
    // what is there; aliasing would show black and white bands. (Measured 2026-12-24: a mean
    // distance of 0.5 grey levels; a 3840x2160 image repaints in 800x450 in 3.4 ms, so the view
    // needs no pyramid: one made with QImage::scaled cost 233 ms a new frame.)
    QImage stripes(1600, 1200, QImage::Format_RGB32);
    for (int y = 0; y < stripes.height(); ++y) {
      auto* row = reinterpret_cast<QRgb*>(stripes.scanLine(y));
      for (int x = 0; x < stripes.width(); ++x) row[x] = x % 2 ? qRgb(255, 255, 255) : qRgb(0, 0, 0);
    }
    FrameImageView v;
    v.resize(400, 300);
    v.setImage(stripes);
    const QImage shown = v.grab().toImage();
    double sum = 0, worst = 0;
    int n = 0;
    for (int y = 50; y < 250; y += 3)
      for (int x = 50; x < 350; x += 3) {
        const double e = std::abs(qGray(shown.pixel(x, y)) - 127.5);
        sum += e, worst = std::max(worst, e), ++n;
      }
    QVERIFY2(sum / n < 8 && worst < 40, qPrintable(QString("mean %1, worst %2").arg(sum / n).arg(worst)));
  }

  void aNewImageSizeFitsAgainTheSameSizeKeepsTheZoom() {
    FrameImageView v;
    fitted(v);
    sendWheel(&v, QPointF(200, 200), 240);
    const double zoomed = v.zoom();
    QImage same = halves();
    same.setPixelColor(5, 5, Qt::green);
    v.setImage(same, QRect(5, 5, 1, 1));  // one stroke's pixels changed
    QCOMPARE(v.zoom(), zoomed);
    QCOMPARE(v.image().pixelColor(5, 5), QColor(Qt::green));
    v.setImage(QImage(40, 40, QImage::Format_RGB32));
    QCOMPARE(v.zoom(), 1.0);
    QCOMPARE(v.widgetToImage(QPointF(0, 0)), QPoint(0, 0));  // 10 widget pixels per image pixel, square
    QCOMPARE(v.widgetToImage(QPointF(399, 399)), QPoint(39, 39));
  }
};

QTEST_MAIN(FrameImageViewTest)
#include "frame_image_view_test.moc"
