// The Objects workspace's name tags over the 2D view (widgets/views/tag_layout, drawn by
// FrameImageView::paintOutlines): beside their shapes and none over another. Seen on the UW
// table_1 recording (objects_uw_table.png, 2026-12-24): "object 12" covered the tag of the object
// beside it, both tagged at their top left corners.
#include <QtTest/QtTest>

#include "widgets/views/frame_image_view.h"
#include "widgets/views/tag_layout.h"

using tof::widgets::FrameImageView;
using tof::widgets::layoutTags;

namespace {

/// True if `tag` lies beside `shape`: within a tag's height (and a pixel) of it, or on it.
bool beside(const QRectF& tag, const QRectF& shape) {
  const double reach = tag.height() + 1.5;
  return tag.intersects(shape.adjusted(-reach, -reach, reach, reach));
}

void expectClearInViewAndBeside(const QVector<QRectF>& tags, const QVector<QRectF>& shapes, const QRectF& view) {
  QCOMPARE(tags.size(), shapes.size());
  for (int i = 0; i < tags.size(); ++i) {
    QVERIFY2(view.contains(tags[i]), qPrintable(QString("tag %1 leaves the view").arg(i)));
    QVERIFY2(beside(tags[i], shapes[i]), qPrintable(QString("tag %1 is far from its shape").arg(i)));
    for (int j = 0; j < i; ++j)
      QVERIFY2(!tags[i].intersects(tags[j]), qPrintable(QString("tags %1 and %2 overlap").arg(j).arg(i)));
  }
}

/// The bounding box of the pixels of exactly `c` in `img` (empty if none).
QRect boxOf(const QImage& img, QColor c) {
  QRect box;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (img.pixelColor(x, y) == c) box |= QRect(x, y, 1, 1);
  return box;
}

/// A square ring of image pixels.
QPolygonF square(double x, double y, double side) {
  return QPolygonF({QPointF(x, y), QPointF(x + side, y), QPointF(x + side, y + side), QPointF(x, y + side)});
}

}  // namespace

class TagLayoutTest : public QObject {
  Q_OBJECT

 private Q_SLOTS:
  void aLoneTagSitsAboveItsTopLeftCorner() {
    const QRectF shape(100, 100, 40, 60), view(0, 0, 400, 300);
    const QVector<QRectF> tags = layoutTags({shape}, {QSizeF(90, 16)}, view);
    QCOMPARE(tags.front(), QRectF(100, 83, 90, 16));
    // at the view's top edge it goes inside the shape's top, and at its right edge it moves in
    QCOMPARE(layoutTags({QRectF(350, 5, 40, 60)}, {QSizeF(90, 16)}, view).front(), QRectF(310, 6, 90, 16));
  }

  void tagsOfShapesSideBySideDoNotOverlap() {
    // two objects 20 px apart, tops level: tagged at their top left corners the tags overlapped
    const QVector<QRectF> shapes = {QRectF(100, 100, 40, 60), QRectF(120, 100, 40, 60)};
    const QVector<QSizeF> sizes = {QSizeF(90, 16), QSizeF(90, 16)};
    const QRectF view(0, 0, 400, 300);
    QVERIFY(QRectF(100, 83, 90, 16).intersects(QRectF(120, 83, 90, 16)));  // the placement before
    const QVector<QRectF> tags = layoutTags(shapes, sizes, view);
    expectClearInViewAndBeside(tags, shapes, view);
    QCOMPARE(tags[0], QRectF(100, 83, 90, 16));  // the first keeps its place
  }

  void aCrowdOfTagsIsStackedClearInsideTheView() {
    // eight objects on top of each other near the view's right edge, at its top
    QVector<QRectF> shapes;
    QVector<QSizeF> sizes;
    for (int i = 0; i < 8; ++i) {
      shapes << QRectF(330 + 3 * i, 4 + 2 * i, 50, 80);
      sizes << QSizeF(70 + 5 * i, 16);
    }
    const QRectF view(0, 0, 400, 300);
    const QVector<QRectF> tags = layoutTags(shapes, sizes, view);
    QCOMPARE(tags.size(), shapes.size());
    for (int i = 0; i < tags.size(); ++i) {
      QVERIFY(view.contains(tags[i]));
      for (int j = 0; j < i; ++j) QVERIFY2(!tags[i].intersects(tags[j]), qPrintable(QString("%1 / %2").arg(j).arg(i)));
    }
  }

  void moreTagsThanTheViewHoldsKeepTheirFirstPlace() {
    // a view one tag high: the second tag has nowhere clear and keeps its first place
    const QVector<QRectF> shapes = {QRectF(10, 2, 30, 10), QRectF(12, 2, 30, 10)};
    const QVector<QRectF> tags = layoutTags(shapes, {QSizeF(60, 16), QSizeF(60, 16)}, QRectF(0, 0, 100, 18));
    QCOMPARE(tags.size(), 2);
    QVERIFY(QRectF(0, 0, 100, 18).contains(tags[1]));
  }

  void theViewDrawsSideBySideTagsApart() {
    // The 2D view as the Objects workspace fills it: two detections side by side on a black frame,
    // tagged red and blue; the plates' pixels (the tag colour at alpha 210 over black) are found
    // in the grab and must not share a pixel.
    FrameImageView v;
    v.resize(400, 300);
    QImage black(200, 150, QImage::Format_RGB32);
    black.fill(Qt::black);
    v.setImage(black);  // 2 widget pixels an image pixel
    FrameImageView::Outline a, b;
    a.rings = {square(50, 50, 20)};
    a.caption = "object 11";
    a.colour = QColor(255, 0, 0);
    b.rings = {square(60, 50, 20)};
    b.caption = "object 12";
    b.colour = QColor(0, 0, 255);
    v.setOutlines({a, b});
    const QImage shown = v.grab().toImage();
    const QRect red = boxOf(shown, QColor(210, 0, 0)), blue = boxOf(shown, QColor(0, 0, 210));
    QVERIFY(!red.isEmpty());
    QVERIFY(!blue.isEmpty());
    QVERIFY2(!red.intersects(blue), qPrintable(QString("red plate %1,%2 %3x%4 and blue plate %5,%6 %7x%8 overlap")
                                                   .arg(red.x()).arg(red.y()).arg(red.width()).arg(red.height())
                                                   .arg(blue.x()).arg(blue.y()).arg(blue.width()).arg(blue.height())));
    // each plate as wide as its caption (the whole tag is drawn, not cut by the other)
    const QFontMetrics m(v.font());
    QVERIFY(red.width() >= m.horizontalAdvance("object 11"));
    QVERIFY(blue.width() >= m.horizontalAdvance("object 12"));
  }
};

QTEST_MAIN(TagLayoutTest)
#include "tag_layout_test.moc"
