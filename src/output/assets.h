/* Private: files embedded in the library at build time (cmake/embed.c, CMakeLists.txt), each
 * NUL-terminated, with its length in bytes (without the NUL). */
#ifndef JAW_OUTPUT_ASSETS_H
#define JAW_OUTPUT_ASSETS_H

/* The viewer page's template, its script and its style sheet (src/output/view/). */
extern const unsigned char jaw_asset_view_html[];
extern const unsigned long jaw_asset_view_html_len;
extern const unsigned char jaw_asset_view_js[];
extern const unsigned long jaw_asset_view_js_len;
extern const unsigned char jaw_asset_view_css[];
extern const unsigned long jaw_asset_view_css_len;
/* three.js (Debian's libjs-three: build/three.min.js) and its OrbitControls
 * (examples/js/controls/OrbitControls.js), inlined into the viewer page. */
extern const unsigned char jaw_asset_three_js[];
extern const unsigned long jaw_asset_three_js_len;
extern const unsigned char jaw_asset_orbit_js[];
extern const unsigned long jaw_asset_orbit_js_len;

#endif
