// What the build embeds in the binary for the viewer page: the page template (viewer/page.html),
// the bundled script (viewer/src/main.js with three.js) and three.js's licence. The definitions
// are generated: by viewer/build.mjs when npm was found at configure time, otherwise by
// src/view/CMakeLists.txt with kViewerBuilt false and the reason.
#pragma once

namespace corridor::view_detail {

extern const bool kViewerBuilt;
extern const char* const kViewerUnavailableReason;
extern const char* const kThreeVersion;
// The template's placeholders, each replaced once: {{TITLE}}, {{THREE_VERSION}},
// {{THREE_LICENSE}}, {{DATA}}, {{SCRIPT}}.
extern const char* const kPageTemplate;
extern const char* const kViewerScript;
extern const char* const kThreeLicense;

}  // namespace corridor::view_detail
