#!/usr/bin/env bash
# Installing: `cmake --install` into a temporary prefix puts geoloc, the
# bundled scenes (with their assets), the example dataset and the docs in
# the GNUInstallDirs places, and the installed geoloc runs from there (its
# --version, a synthetic and a rendered bundled scenario, the example
# dataset, check's ground texture found beside it, the image module in
# lib/geoloc); the CMake package (headers, static libraries,
# lib/cmake/Geoloc) builds the README's C++ example as a project outside the
# tree with find_package(Geoloc), and it prints the truth of its synthetic
# flight; CPack builds a
# Debian package of the same files whose geoloc runs too.
#   install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -u
build="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0
fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

prefix="$work/prefix"
if cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1; then
  ok "cmake --install --prefix $prefix"
else
  fail "cmake --install"; tail -5 "$work/install.log"; exit 1
fi
data="$prefix/share/geoloc"
for f in bin/geoloc lib/geoloc/geoloc_imaging.so share/geoloc/scenes/paper/overflight.yaml share/geoloc/scenes/tags/overflight_tags.yaml \
         share/geoloc/scenes/datasets/overflight-small/dataset.yaml share/geoloc/assets/ground_clutter.png \
         share/geoloc/assets/crate.gltf share/doc/geoloc/README.md share/doc/geoloc/dataset-format.md \
         share/doc/geoloc/outputs.md share/geoloc/scenes/templates/overflight.yaml \
         share/geoloc/scenes/templates/loiter.yaml; do
  [ -s "$prefix/$f" ] || fail "install: $prefix/$f missing"
done
geoloc="$prefix/bin/geoloc"
built=$("$build/app/geoloc" --version 2>&1)
installed=$("$geoloc" --version 2>&1)
if [ "$installed" = "$built" ]; then ok "installed --version: $installed"; else fail "--version: '$installed' vs '$built'"; fi

run() {  # run NAME -- args: the installed geoloc must exit 0
  local name="$1"; shift 2
  if (cd "$work" && timeout 300 "$geoloc" "$@" >"$work/$name.log" 2>&1); then ok "installed: $name"; else
    fail "installed: $name"; tail -5 "$work/$name.log"; fi
}
run paper_synthetic -- run "$data/scenes/paper/overflight.yaml" --out "$work/o_paper"
run tags_rendered -- run "$data/scenes/tags/overflight_tags.yaml" --out "$work/o_tags" \
  --set camera.width_px=320 --set camera.height_px=240 --set render.spp=1
run example_dataset -- estimate "$data/scenes/datasets/overflight-small" --out "$work/o_example"
run template_new -- scenario new --template loiter --out "$work/loiter.yaml"
run template_check -- scenario check "$work/loiter.yaml"
"$geoloc" check --help >"$work/check_help.log" 2>&1
grep -qF "$data/assets/ground_clutter.png" "$work/check_help.log" &&
  ok "installed check: its ground texture from $data" || fail "check's default ground is not the installed one"

# The CMake package (cmake/InstallPackage.cmake): headers, static libraries
# and lib/cmake/Geoloc, against which a project outside the tree builds the
# README's C++ example (extracted at configure time into the build tree) with
# find_package(Geoloc) and Geoloc::estimator.
for f in include/geoloc/estimator/calibration.h include/geoloc/geometry/rotation.h \
         include/geoloc/random/random.h include/geoloc/util/text.h include/geoloc/scenes/scenario.h \
         include/geoloc/scenes/geodetic.h include/geoloc/renderer/frame_renderer.h \
         include/geoloc/harness/io/csv_table.h include/geoloc/harness/study/sweep.h \
         include/geoloc/harness/imaging/frame_pipeline.h lib/libgeoloc_estimator.a \
         lib/libgeoloc_harness_imaging.a lib/cmake/Geoloc/GeolocConfig.cmake \
         lib/cmake/Geoloc/GeolocConfigVersion.cmake lib/cmake/Geoloc/GeolocTargets.cmake \
         share/geoloc/scenes/studies/image_formation.yaml; do
  [ -s "$prefix/$f" ] || fail "install: $prefix/$f missing"
done
consumer="$work/consumer"
mkdir -p "$consumer"
cp "$build/tests/readme_example/readme_example.cpp" "$consumer/"
cat >"$consumer/CMakeLists.txt" <<'EOF_CMAKE'
cmake_minimum_required(VERSION 3.16)
project(readme_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Geoloc 0.1 REQUIRED)
add_executable(readme_example readme_example.cpp)
target_link_libraries(readme_example PRIVATE Geoloc::estimator)
EOF_CMAKE
if cmake -S "$consumer" -B "$consumer/build" -DCMAKE_BUILD_TYPE=Release \
       -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
       >"$work/consumer_configure.log" 2>&1 &&
   cmake --build "$consumer/build" >"$work/consumer_build.log" 2>&1; then
  ok "find_package(Geoloc) outside the tree: the README example builds"
else
  fail "the README example against the installed package"
  tail -15 "$work/consumer_configure.log" "$work/consumer_build.log" 2>/dev/null
fi
geoloc_dir=$(sed -n 's/^Geoloc_DIR:PATH=//p' "$consumer/build/CMakeCache.txt" 2>/dev/null)
[ "$geoloc_dir" = "$prefix/lib/cmake/Geoloc" ] && ok "found the package in $geoloc_dir" ||
  fail "Geoloc_DIR is '$geoloc_dir', not $prefix/lib/cmake/Geoloc"
grep -q -- "-isystem $prefix/include\|-I$prefix/include" "$consumer/build/CMakeFiles/readme_example.dir/flags.make" &&
  ! grep -qE -- "$src/(estimator|geometry)/include" "$consumer/build/CMakeFiles/readme_example.dir/flags.make" &&
  ok "the example compiles against $prefix/include only" ||
  fail "the example's include path: $(grep CXX_INCLUDES "$consumer/build/CMakeFiles/readme_example.dir/flags.make")"
# The truth the example's synthetic overflight implies: the AHRS yaw reads
# 30 deg off, the UAV flies 45 m above the GOI (h = z_GOI - z_UAV = -45 m),
# the target lies at north 30, east 8, down 0; and the GOI is in the 30 deg
# view (|x|, |y| < 0.27 in normalised coordinates) of the camera pitched 45
# deg down while the GOI's ground distance d = 100 - 3.44 t satisfies
# |(45 - d) / (d + 45)| < 0.27 (x = 0 on the track), counted here.
if example_out=$("$consumer/build/readme_example" 2>&1); then
  ok "the example exits 0 (it recovered the yaw bias to 1e-6 rad)"
else
  fail "the example exited non-zero: $example_out"
fi
echo "$example_out" | sed 's/^/    /'
if /usr/bin/python3 - "$example_out" <<'EOF_PY'; then ok "the example's output is the overflight's truth"; else fail "the example's output"; fi
import re, sys
out = sys.argv[1]
n = sum(1 for frame in range(134)
        if abs((45 - (100 - 3.44 * frame / 4)) / ((100 - 3.44 * frame / 4) + 45)) < 0.27)
m = re.search(r'^(\d+) GOI bearings: yaw bias ([-\d.]+) deg, h ([-\d.]+) m \(ok\)$', out, re.M)
assert m, out
assert int(m.group(1)) == n, (m.group(1), n)
assert abs(float(m.group(2)) - 30) < 1e-6 and abs(float(m.group(3)) + 45) < 1e-6, m.groups()
t = re.search(r'^target: north ([-\d.]+) m, east ([-\d.]+) m, down ([-\d.]+) m \(ok\)$', out, re.M)
assert t, out
for got, want in zip(map(float, t.groups()), (30, 8, 0)):
    assert abs(got - want) < 1e-3, (t.groups(), (30, 8, 0))
print('    %d GOI bearings in view, as counted from the track' % n)
EOF_PY

# The Debian package: the same files under /usr, a Depends line from the
# libraries geoloc links, and a geoloc that runs once unpacked.
if (cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg") >"$work/cpack.log" 2>&1; then
  deb=$(ls "$work"/pkg/geoloc_*.deb 2>/dev/null | head -1)
  if [ -n "$deb" ]; then ok "cpack: $(basename "$deb")"; else fail "cpack made no .deb"; fi
else
  fail "cpack"; tail -5 "$work/cpack.log"; deb=""
fi
if [ -n "$deb" ]; then
  dpkg-deb -c "$deb" >"$work/deb_contents.log"
  for f in ./usr/bin/geoloc ./usr/lib/geoloc/geoloc_imaging.so \
           ./usr/share/geoloc/scenes/tags/overflight_tags.yaml \
           ./usr/share/geoloc/assets/ground_clutter.png ./usr/share/doc/geoloc/README.md \
           ./usr/share/geoloc/scenes/studies/image_formation.yaml; do
    grep -q " $f\$" "$work/deb_contents.log" || fail "package: $f missing"
  done
  # The CMake package is the install's alone: no headers or static libraries.
  grep -qE ' ./usr/(include/|lib/libgeoloc_|lib/cmake/)' "$work/deb_contents.log" &&
    fail "package: holds the development files" || ok "package: no development files"
  depends=$(dpkg-deb -f "$deb" Depends)
  [ -n "$depends" ] && ok "package Depends: ${depends:0:80}..." || fail "package: no Depends"
  dpkg-deb -x "$deb" "$work/unpacked"
  if "$work/unpacked/usr/bin/geoloc" --version | grep -qF "$built"; then
    ok "unpacked package: geoloc --version"
  else
    fail "unpacked package: geoloc --version"
  fi
  # The image commands load the module from the package's lib/geoloc.
  if "$work/unpacked/usr/bin/geoloc" render --help >"$work/unpacked_render.log" 2>&1; then
    ok "unpacked package: geoloc render --help (the image module found)"
  else
    fail "unpacked package: geoloc render --help"; tail -3 "$work/unpacked_render.log"
  fi
fi

if [ "$failures" -gt 0 ]; then echo "$failures install check(s) failed"; exit 1; fi
echo "all install checks passed"
