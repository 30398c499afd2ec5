// Renders the application's SVG icon as a square PNG, for the hicolor sizes that desktops
// without SVG support look up. Build-time tool: render_icon IN.svg OUT.png SIZE
#include <QFile>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QSvgRenderer>
#include <cstdio>
#include <cstdlib>

int main(int argc, char* argv[]) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: render_icon IN.svg OUT.png SIZE\n");
    return 2;
  }
  const int size = std::atoi(argv[3]);
  if (size < 16 || size > 1024) {
    std::fprintf(stderr, "render_icon: SIZE must be 16..1024, got \"%s\"\n", argv[3]);
    return 2;
  }
  // Offscreen: the build machine needs no display.
  qputenv("QT_QPA_PLATFORM", "offscreen");
  QGuiApplication app(argc, argv);
  QSvgRenderer svg(QString::fromLocal8Bit(argv[1]));
  if (!svg.isValid()) {
    std::fprintf(stderr, "render_icon: cannot read the SVG \"%s\"\n", argv[1]);
    return 1;
  }
  QImage image(size, size, QImage::Format_ARGB32_Premultiplied);
  image.fill(Qt::transparent);
  {
    QPainter p(&image);
    p.setRenderHint(QPainter::Antialiasing);
    svg.render(&p, QRectF(0, 0, size, size));
  }
  // Written under a temporary name and renamed, so an interrupted build leaves no half icon.
  const QString out = QString::fromLocal8Bit(argv[2]);
  const QString tmp = out + QStringLiteral(".tmp");
  if (!image.save(tmp, "PNG") || (QFile::exists(out) && !QFile::remove(out)) ||
      !QFile::rename(tmp, out)) {
    std::fprintf(stderr, "render_icon: cannot write \"%s\"\n", argv[2]);
    return 1;
  }
  return 0;
}
