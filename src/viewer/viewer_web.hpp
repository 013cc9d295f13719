#pragma once
// Internal to src/viewer: the page's template, styles and script
// (src/viewer/web), compiled in by CMake (src/viewer/web.cmake).

namespace ctamp::viewer::web {
extern const char* const kViewerHtml;
extern const char* const kViewerCss;
extern const char* const kViewerJs;
}  // namespace ctamp::viewer::web
