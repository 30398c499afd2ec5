#pragma once

#include <QIcon>

class QApplication;

namespace lidarmap::app {

// The application's look: Qt's Fusion style with a dark palette that matches the scan view.
// Called once, after the QApplication exists (by main() and by the GUI tests).
void applyDarkTheme(QApplication& app);

// Icons drawn in code, so they need no image plug-in and scale to any size.
QIcon appIcon();
QIcon connectIcon();
QIcon disconnectIcon();
QIcon fitIcon();
QIcon openIcon();   // a folder
QIcon saveIcon();   // a map sheet with a downward arrow
QIcon resetIcon();  // a circular arrow

}  // namespace lidarmap::app
