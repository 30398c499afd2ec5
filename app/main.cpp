// lidarmap: the LidarMap Workstation GUI.
//
//   lidarmap [--connect HOST:PORT | --emulator | --open RECORDING] [--world NAME] [--speed X]
//            [--no-connect] [--screenshot FILE [--after SECONDS]]
//
// By default the window opens connected to the built-in emulator (a simulated LMS100 on
// 127.0.0.1) scanning the "lab" world, and maps what it sees.

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QFileInfo>
#include <QPixmap>
#include <QStandardPaths>
#include <QTimer>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app_info.h"
#include "main_window.h"
#include "session/source_spec.h"
#include "sim/world.h"
#include "theme.h"

namespace {

constexpr int kUsageError = 2;
constexpr int kNoDisplay = 3;

bool envSet(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0';
}

void printError(const QString& message) {
  std::fprintf(stderr, "lidarmap: %s\n", message.toLocal8Bit().constData());
}

}  // namespace

int main(int argc, char* argv[]) {
  using lidarmap::app::kAppName;
  using lidarmap::app::kAppVersion;

  // Parse before QApplication exists: --help, --version and usage errors must work without a
  // display.
  QStringList args;
  for (int i = 0; i < argc; ++i) args << QString::fromLocal8Bit(argv[i]);

  QCommandLineParser parser;
  parser.setApplicationDescription(
      QStringLiteral("%1: map indoor spaces with a SICK LMS100 laser scanner.\n"
                     "Without options, opens connected to the built-in emulator (world \"lab\").\n"
                     "For headless use (record, replay, map, export) run lidarmap-cli.")
          .arg(QString::fromLatin1(kAppName)));
  const QCommandLineOption help_opt({QStringLiteral("h"), QStringLiteral("help")},
                                    QStringLiteral("Show this help and exit."));
  const QCommandLineOption version_opt(QStringLiteral("version"),
                                       QStringLiteral("Show the version and exit."));
  const QCommandLineOption connect_opt(
      QStringLiteral("connect"), QStringLiteral("Connect to the LMS100 at HOST:PORT (port 2111)."),
      QStringLiteral("HOST:PORT"));
  const QCommandLineOption emulator_opt(
      QStringLiteral("emulator"),
      QStringLiteral("Connect to the built-in emulator (the default)."));
  const QCommandLineOption world_opt(
      QStringLiteral("world"),
      QStringLiteral(
          "The emulator's world: lab, corridor, room, wall, or a map yaml (default lab)."),
      QStringLiteral("NAME"), QStringLiteral("lab"));
  const QCommandLineOption open_opt(
      QStringLiteral("open"),
      QStringLiteral("Replay a recording (ROS 2 or ROS 1 bag, or CARMEN log) through the mapper at start-up."),
      QStringLiteral("RECORDING"));
  const QCommandLineOption speed_opt(
      QStringLiteral("speed"),
      QStringLiteral("Replay speed of recordings: 0.1 to 1000 (1 = real time) or max (default 1)."),
      QStringLiteral("X"), QStringLiteral("1"));
  const QCommandLineOption no_connect_opt(QStringLiteral("no-connect"),
                                          QStringLiteral("Open the window without connecting."));
  const QCommandLineOption screenshot_opt(
      QStringLiteral("screenshot"),
      QStringLiteral("Save the window as a PNG after --after seconds, then quit."),
      QStringLiteral("FILE"));
  const QCommandLineOption after_opt(QStringLiteral("after"),
                                     QStringLiteral("Seconds before the screenshot (default 3)."),
                                     QStringLiteral("SECONDS"), QStringLiteral("3"));
  parser.addOptions({help_opt, version_opt, connect_opt, emulator_opt, open_opt, world_opt,
                     speed_opt, no_connect_opt, screenshot_opt, after_opt});

  if (!parser.parse(args)) {
    printError(parser.errorText() + QStringLiteral(" (see lidarmap --help)"));
    return kUsageError;
  }
  if (parser.isSet(help_opt)) {
    const QCoreApplication core(argc, argv);  // helpText() names the program from it
    std::fputs(parser.helpText().toLocal8Bit().constData(), stdout);
    return 0;
  }
  if (parser.isSet(version_opt)) {
    std::printf("lidarmap %s\n", kAppVersion);
    return 0;
  }
  if (!parser.positionalArguments().isEmpty()) {
    printError(QStringLiteral("unexpected argument \"%1\" (see lidarmap --help)")
                   .arg(parser.positionalArguments().first()));
    return kUsageError;
  }
  if (parser.isSet(connect_opt) && parser.isSet(emulator_opt)) {
    printError(QStringLiteral("--connect and --emulator exclude each other"));
    return kUsageError;
  }
  if (parser.isSet(connect_opt) && parser.isSet(world_opt)) {
    printError(QStringLiteral("--world applies to the built-in emulator, not to --connect"));
    return kUsageError;
  }
  if (parser.isSet(open_opt) && (parser.isSet(connect_opt) || parser.isSet(emulator_opt))) {
    printError(QStringLiteral("--open excludes --connect and --emulator"));
    return kUsageError;
  }
  if (parser.isSet(open_opt) && parser.isSet(world_opt)) {
    printError(QStringLiteral("--world applies to the built-in emulator, not to --open"));
    return kUsageError;
  }
  if (parser.isSet(no_connect_opt) &&
      (parser.isSet(connect_opt) || parser.isSet(emulator_opt) || parser.isSet(open_opt))) {
    printError(QStringLiteral("--no-connect excludes --connect, --emulator and --open"));
    return kUsageError;
  }

  lidarmap::app::MainWindowOptions options;
  if (parser.isSet(connect_opt)) {
    const QString text = parser.value(connect_opt);
    const auto spec = lidarmap::session::parseSourceSpec(text.toStdString());
    if (!spec) {
      printError(QStringLiteral("--connect: %1").arg(QString::fromStdString(spec.error())));
      return kUsageError;
    }
    options.source = text;
  }
  options.world = parser.value(world_opt);
  {
    const std::vector<std::string> worlds = lidarmap::sim::World::builtinNames();
    const bool builtin =
        std::find(worlds.begin(), worlds.end(), options.world.toStdString()) != worlds.end();
    if (!builtin && !QFileInfo(options.world).isFile()) {
      QStringList names;
      for (const std::string& n : worlds) names << QString::fromStdString(n);
      printError(QStringLiteral("--world: \"%1\" is neither a built-in world (%2) nor a map yaml")
                     .arg(options.world, names.join(QStringLiteral(", "))));
      return kUsageError;
    }
  }
  options.connect_at_start = !parser.isSet(no_connect_opt);
  if (parser.isSet(open_opt)) {
    const QString path = parser.value(open_opt);
    const QFileInfo info(path);
    if (!info.isFile() || !info.isReadable()) {
      printError(QStringLiteral("--open: \"%1\" is not a readable file").arg(path));
      return kUsageError;
    }
    options.open_recording = info.absoluteFilePath();
  }
  {
    const QString text = parser.value(speed_opt).trimmed().toLower();
    bool ok = false;
    const double speed = text == QLatin1String("max") ? 0.0 : text.toDouble(&ok);
    if (text != QLatin1String("max") && (!ok || speed < 0.1 || speed > 1000.0)) {
      printError(QStringLiteral("--speed: \"%1\" is not a replay speed (0.1 to 1000, or max)")
                     .arg(parser.value(speed_opt)));
      return kUsageError;
    }
    options.replay_speed = speed;
  }

  const QString screenshot = parser.value(screenshot_opt);
  bool after_ok = false;
  const double after_s = parser.value(after_opt).toDouble(&after_ok);
  if (!after_ok || after_s < 0.0 || after_s > 3600.0) {
    printError(QStringLiteral("--after: \"%1\" is not a number of seconds (0..3600)")
                   .arg(parser.value(after_opt)));
    return kUsageError;
  }
  if (parser.isSet(after_opt) && screenshot.isEmpty()) {
    printError(QStringLiteral("--after needs --screenshot FILE"));
    return kUsageError;
  }

  // Without a display QApplication would abort with a terse message; say what to do instead.
  if (!envSet("QT_QPA_PLATFORM") && !envSet("DISPLAY") && !envSet("WAYLAND_DISPLAY")) {
    printError(QStringLiteral(
        "no display: neither DISPLAY nor WAYLAND_DISPLAY is set, so the window cannot open.\n"
        "  For headless work use the command-line tool: lidarmap-cli --help\n"
        "  (record, replay, map, costmap, export, emulate, rmse).\n"
        "  To run the GUI without a screen: xvfb-run -a lidarmap ...  or  "
        "QT_QPA_PLATFORM=offscreen lidarmap ..."));
    return kNoDisplay;
  }

  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("lidarmap"));
  QApplication::setApplicationDisplayName(QString::fromLatin1(kAppName));
  QApplication::setApplicationVersion(QString::fromLatin1(kAppVersion));
  QApplication::setOrganizationName(QString::fromLatin1(lidarmap::app::kOrganisation));
  lidarmap::app::applyDarkTheme(app);
  QApplication::setWindowIcon(lidarmap::app::appIcon());

  // The window's state, recent files and last connection, in the user's configuration directory.
  // Not for --screenshot, whose pictures must not depend on how the window was left.
  if (screenshot.isEmpty()) {
    options.settings_file =
        QDir(QStandardPaths::writableLocation(QStandardPaths::AppConfigLocation))
            .filePath(QStringLiteral("lidarmap.ini"));
  }
  options.restore_last_connection = !parser.isSet(connect_opt) && !parser.isSet(emulator_opt) &&
                                    !parser.isSet(world_opt);
  lidarmap::app::MainWindow window(options);
  window.show();

  if (!screenshot.isEmpty()) {
    QTimer::singleShot(static_cast<int>(after_s * 1000.0), &window, [&window, screenshot] {
      const bool ok = window.grab().save(screenshot, "PNG");
      if (ok) {
        std::printf("lidarmap: saved %s\n",
                    QDir::toNativeSeparators(QFileInfo(screenshot).absoluteFilePath())
                        .toLocal8Bit()
                        .constData());
      } else {
        printError(QStringLiteral("could not write the screenshot to %1").arg(screenshot));
      }
      QApplication::exit(ok ? 0 : 1);
    });
  }
  return app.exec();
}
