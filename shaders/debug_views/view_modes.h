// Debug-view mapping modes and texture units, shared by debug_views/views.hpp and view.frag (the
// same subset of the preprocessor both languages read, like common/bindings.h).
#ifndef EW_VIEW_MODES_H
#define EW_VIEW_MODES_H

#define VIEW_COLOUR 0     // linear rgb * scale, clamped, sRGB-encoded
#define VIEW_DISPLAY 1    // rgb as stored (already display-encoded: Tonemap.LDR)
#define VIEW_NORMAL 2     // xyz * 0.5 + 0.5
#define VIEW_COMPONENT 3  // one component * scale, lo..hi through viridis
#define VIEW_LINEAR 4     // window depth -> eye distance (near, far), lo..hi through viridis, near bright
#define VIEW_RAW 5        // window depth as stored, lo..hi through viridis, near bright
#define VIEW_LUMINANCE 6  // log2(luminance / ref) in stops, lo..hi through turbo

#define TEX_VIEW_SOURCE 0
#define TEX_VIEW_VIRIDIS 1
#define TEX_VIEW_TURBO 2

#define VIEW_LUT_SIZE 256

#endif
