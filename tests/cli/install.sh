#!/usr/bin/env bash
# Installing: `cmake --install` into a temporary prefix puts geoloc, the
# bundled scenes (with their assets), the example dataset and the docs in
# the GNUInstallDirs places, and the installed geoloc runs from there (its
# --version, a synthetic and a rendered bundled scenario, the example
# dataset, check's ground texture found beside it, the image module in
# lib/geoloc); CPack builds a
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
           ./usr/share/geoloc/assets/ground_clutter.png ./usr/share/doc/geoloc/README.md; do
    grep -q " $f\$" "$work/deb_contents.log" || fail "package: $f missing"
  done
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
