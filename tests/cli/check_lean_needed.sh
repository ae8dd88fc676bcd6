#!/bin/sh
# check_lean_needed.sh FGC_BINARY MEDIA_LIBRARY: fails when the fgc executable links (has a DT_NEEDED
# entry for) OpenCV's videoio / imgcodecs or the GDAL / HDF5 they pull in: those belong to the
# plugin libfgc_media.so, loaded only by the commands that read or write video and image files
# (vision/media_io.h; docs/performance.md "Lean process").
set -eu
fgc="$1"
media="$2"
needed=$(readelf -d "$fgc" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p')
[ -n "$needed" ] || { echo "$fgc: no NEEDED entries read (readelf missing?)"; exit 1; }
bad=$(printf '%s\n' "$needed" | grep -E '^lib(opencv_videoio|opencv_imgcodecs|gdal|hdf5)' || true)
if [ -n "$bad" ]; then
  echo "$fgc must not link these (they go through $media):"
  printf '  %s\n' $bad
  exit 1
fi
[ -f "$media" ] || { echo "$media: missing (the media plugin is built with fgc)"; exit 1; }
readelf -d "$media" | grep -q 'libopencv_videoio' || { echo "$media: does not link videoio"; exit 1; }
echo "ok: $fgc NEEDED: $(printf '%s ' $needed)"
