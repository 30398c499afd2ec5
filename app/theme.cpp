#include "theme.h"

#include <QApplication>
#include <QPainter>
#include <QPainterPath>
#include <QPalette>
#include <QPixmap>
#include <QStyleFactory>
#include <cmath>
#include <functional>

namespace lidarmap::app {

void applyDarkTheme(QApplication& app) {
  app.setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  QPalette p;
  const QColor window(0x23, 0x27, 0x2e);
  const QColor base(0x1a, 0x1d, 0x23);
  const QColor text(0xd8, 0xdd, 0xe5);
  const QColor disabled(0x6b, 0x73, 0x80);
  const QColor accent(0x2f, 0x8f, 0xd8);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, window);
  p.setColor(QPalette::ToolTipBase, QColor(0x30, 0x35, 0x3e));
  p.setColor(QPalette::ToolTipText, text);
  p.setColor(QPalette::PlaceholderText, disabled);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, QColor(0x2d, 0x32, 0x3a));
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, QColor(0xff, 0x60, 0x60));
  p.setColor(QPalette::Light, QColor(0x3a, 0x40, 0x4a));
  p.setColor(QPalette::Midlight, QColor(0x33, 0x38, 0x41));
  p.setColor(QPalette::Mid, QColor(0x26, 0x2a, 0x31));
  p.setColor(QPalette::Dark, QColor(0x15, 0x17, 0x1b));
  p.setColor(QPalette::Shadow, QColor(0x0a, 0x0b, 0x0d));
  p.setColor(QPalette::Highlight, accent);
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::Link, QColor(0x5c, 0xb0, 0xf0));
  for (QPalette::ColorRole r : {QPalette::WindowText, QPalette::Text, QPalette::ButtonText}) {
    p.setColor(QPalette::Disabled, r, disabled);
  }
  p.setColor(QPalette::Disabled, QPalette::Highlight, QColor(0x3a, 0x40, 0x4a));
  app.setPalette(p);
  app.setStyleSheet(
      QStringLiteral("QToolBar { border: none; spacing: 6px; padding: 4px 6px; }"
                     "QToolBar QLabel { padding-left: 4px; color: #9aa5b4; }"
                     "QStatusBar { border-top: 1px solid #15171b; }"
                     "QStatusBar QLabel { padding: 0 8px; }"
                     "QStatusBar::item { border: none; }"));
}

namespace {

QIcon drawnIcon(const std::function<void(QPainter&, double)>& draw) {
  QIcon icon;
  for (int size : {16, 22, 24, 32, 48, 64, 128, 256}) {
    QPixmap pm(size, size);
    pm.fill(Qt::transparent);
    QPainter p(&pm);
    p.setRenderHint(QPainter::Antialiasing);
    draw(p, size);
    p.end();
    icon.addPixmap(pm);
  }
  return icon;
}

}  // namespace

QIcon appIcon() {
  return drawnIcon([](QPainter& p, double s) {
    const QRectF r(s * 0.04, s * 0.04, s * 0.92, s * 0.92);
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x1d, 0x22, 0x2a));
    p.drawRoundedRect(r, s * 0.18, s * 0.18);
    // The 270 degree field of view, open at the back, with a few scan points.
    const QPointF c(s / 2.0, s * 0.56);
    QPainterPath fov;
    const double rr = s * 0.36;
    const QRectF arc(c.x() - rr, c.y() - rr, 2 * rr, 2 * rr);
    fov.moveTo(c);
    fov.arcTo(arc, -45, 270);
    fov.closeSubpath();
    p.setBrush(QColor(0x4a, 0x8f, 0xd8, 90));
    p.drawPath(fov);
    p.setBrush(QColor(0x38, 0xe0, 0xa0));
    const double dot = std::max(1.5, s * 0.045);
    for (int i = 0; i < 9; ++i) {
      const double a = (-40.0 + i * 32.5) * M_PI / 180.0;
      const double d = rr * (0.75 + 0.2 * std::sin(i * 1.7));
      p.drawEllipse(QPointF(c.x() + d * std::cos(a), c.y() - d * std::sin(a)), dot, dot);
    }
    QPainterPath chevron;
    chevron.moveTo(c + QPointF(0, -s * 0.12));
    chevron.lineTo(c + QPointF(s * 0.08, s * 0.08));
    chevron.lineTo(c + QPointF(0, s * 0.04));
    chevron.lineTo(c + QPointF(-s * 0.08, s * 0.08));
    chevron.closeSubpath();
    p.setBrush(QColor(0xf2, 0xf4, 0xf7));
    p.drawPath(chevron);
  });
}

QIcon connectIcon() {
  return drawnIcon([](QPainter& p, double s) {
    QPainterPath tri;
    tri.moveTo(s * 0.28, s * 0.18);
    tri.lineTo(s * 0.82, s * 0.5);
    tri.lineTo(s * 0.28, s * 0.82);
    tri.closeSubpath();
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x38, 0xd0, 0x8c));
    p.drawPath(tri);
  });
}

QIcon disconnectIcon() {
  return drawnIcon([](QPainter& p, double s) {
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0xe0, 0x5d, 0x5d));
    p.drawRoundedRect(QRectF(s * 0.24, s * 0.24, s * 0.52, s * 0.52), s * 0.06, s * 0.06);
  });
}

QIcon fitIcon() {
  return drawnIcon([](QPainter& p, double s) {
    QPen pen(QColor(0xd8, 0xdd, 0xe5), std::max(1.5, s * 0.09), Qt::SolidLine, Qt::RoundCap,
             Qt::RoundJoin);
    p.setPen(pen);
    const double a = s * 0.18, b = s * 0.82, l = s * 0.22;
    for (const QPointF& c : {QPointF(a, a), QPointF(b, a), QPointF(a, b), QPointF(b, b)}) {
      const double dx = c.x() < s / 2 ? l : -l;
      const double dy = c.y() < s / 2 ? l : -l;
      p.drawLine(c, c + QPointF(dx, 0));
      p.drawLine(c, c + QPointF(0, dy));
    }
    p.setBrush(QColor(0x38, 0xe0, 0xa0));
    p.setPen(Qt::NoPen);
    p.drawEllipse(QPointF(s / 2, s / 2), s * 0.1, s * 0.1);
  });
}

QIcon openIcon() {
  return drawnIcon([](QPainter& p, double s) {
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0xc9, 0x9a, 0x3e));
    QPainterPath back;
    back.moveTo(s * 0.12, s * 0.26);
    back.lineTo(s * 0.40, s * 0.26);
    back.lineTo(s * 0.48, s * 0.34);
    back.lineTo(s * 0.86, s * 0.34);
    back.lineTo(s * 0.86, s * 0.80);
    back.lineTo(s * 0.12, s * 0.80);
    back.closeSubpath();
    p.drawPath(back);
    p.setBrush(QColor(0xf0, 0xc2, 0x5c));
    QPainterPath front;
    front.moveTo(s * 0.20, s * 0.44);
    front.lineTo(s * 0.94, s * 0.44);
    front.lineTo(s * 0.84, s * 0.80);
    front.lineTo(s * 0.10, s * 0.80);
    front.closeSubpath();
    p.drawPath(front);
  });
}

QIcon saveIcon() {
  return drawnIcon([](QPainter& p, double s) {
    // A map sheet: light, with a dark wall outline.
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0xe8, 0xea, 0xe6));
    p.drawRoundedRect(QRectF(s * 0.14, s * 0.12, s * 0.72, s * 0.60), s * 0.06, s * 0.06);
    QPen wall(QColor(0x2a, 0x2f, 0x36), std::max(1.2, s * 0.07), Qt::SolidLine, Qt::SquareCap,
              Qt::MiterJoin);
    p.setPen(wall);
    p.setBrush(Qt::NoBrush);
    QPainterPath walls;
    walls.moveTo(s * 0.26, s * 0.56);
    walls.lineTo(s * 0.26, s * 0.24);
    walls.lineTo(s * 0.74, s * 0.24);
    walls.lineTo(s * 0.74, s * 0.40);
    p.drawPath(walls);
    // The arrow down into a tray.
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0x3c, 0xa0, 0xf0));
    QPainterPath arrow;
    arrow.moveTo(s * 0.44, s * 0.40);
    arrow.lineTo(s * 0.56, s * 0.40);
    arrow.lineTo(s * 0.56, s * 0.62);
    arrow.lineTo(s * 0.68, s * 0.62);
    arrow.lineTo(s * 0.50, s * 0.84);
    arrow.lineTo(s * 0.32, s * 0.62);
    arrow.lineTo(s * 0.44, s * 0.62);
    arrow.closeSubpath();
    p.drawPath(arrow);
  });
}

QIcon resetIcon() {
  return drawnIcon([](QPainter& p, double s) {
    const QRectF r(s * 0.2, s * 0.2, s * 0.6, s * 0.6);
    QPen pen(QColor(0xd8, 0xdd, 0xe5), std::max(1.5, s * 0.09), Qt::SolidLine, Qt::RoundCap);
    p.setPen(pen);
    p.setBrush(Qt::NoBrush);
    p.drawArc(r, 60 * 16, 280 * 16);
    // The arrow head at the arc's start (60 degrees, counter-clockwise travel).
    const double a = 60.0 * M_PI / 180.0;
    const QPointF tip(r.center().x() + r.width() / 2 * std::cos(a),
                      r.center().y() - r.height() / 2 * std::sin(a));
    QPainterPath head;
    head.moveTo(tip + QPointF(s * 0.16, -s * 0.02));
    head.lineTo(tip + QPointF(-s * 0.04, -s * 0.12));
    head.lineTo(tip + QPointF(-s * 0.02, s * 0.10));
    head.closeSubpath();
    p.setPen(Qt::NoPen);
    p.setBrush(QColor(0xd8, 0xdd, 0xe5));
    p.drawPath(head);
  });
}

}  // namespace lidarmap::app
