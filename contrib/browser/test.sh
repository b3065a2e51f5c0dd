#!/usr/bin/env bash
# The HTML animation in a real browser: Debian's Chromium (installed if missing, as root) opens
# the pages `datamule plan` writes, headless, for the embedded paper scenario (k = 3) and the
# hostile-ids corpus scenario (k = 2), and check_page.py checks the DOM it dumped: at `#t=end`
# the counter reads "N of N sensor nodes read" and every robot sits at the end of its path on its
# end node's circle; left playing, the clock moves; the console shows no error. A screenshot of
# each page at its end is kept in target/browser-test/ (look at it).
#
#   contrib/browser/test.sh
#
# Needs root for the install and the Rust toolchain; DATAMULE may name an already built binary.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
work=${WORK:-$root/target/browser-test}
timeout_seconds=${BROWSER_TEST_TIMEOUT:-60}

browser=$(command -v chromium || true)
if [[ -z $browser ]]; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium >/dev/null
    browser=$(command -v chromium)
fi

if [[ -z ${DATAMULE:-} ]]; then
    cargo build --release --quiet -p datamule-cli --bin datamule
    DATAMULE=$root/target/release/datamule
fi

rm -rf "$work"
mkdir -p "$work"
profile=$(mktemp -d /tmp/datamule-chromium-XXXXXX)
trap 'rm -rf "$profile"' EXIT

# One headless Chromium run: no network, no first-run work, a throwaway profile, the console on
# standard error (appended to $log).
chromium_run() {
    local log=$1
    shift
    timeout "$timeout_seconds" "$browser" --headless --no-sandbox --disable-gpu --disable-quic \
        --no-first-run --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$profile" --enable-logging=stderr --v=0 "$@" 2>>"$log"
}

"$DATAMULE" plan --agents 3 --no-svg --out "$work/plans" >/dev/null
"$DATAMULE" plan tests/corpus/hostile_ids.ron --agents 2 --no-svg --out "$work/plans" >/dev/null

for page in "$work/plans/paper/plan-k3.html" "$work/plans/hostile_ids/plan-k2.html"; do
    name=$(basename "$(dirname "$page")")
    log=$work/$name-console.log
    : >"$log"
    chromium_run "$log" --dump-dom "file://$page#t=end" >"$work/$name-end.html"
    # Left playing for 3 s of virtual time. Headless Chromium does not promise animation frames
    # under virtual time (a run now and then gets none), so up to three tries for the clock to
    # move.
    for _ in 1 2 3; do
        chromium_run "$log" --virtual-time-budget=3000 --run-all-compositor-stages-before-draw \
            --dump-dom "file://$page" >"$work/$name-play.html"
        grep -q 't = 0.0 s' "$work/$name-play.html" || break
    done
    chromium_run "$log" --window-size=1300,1000 --hide-scrollbars \
        --screenshot="$work/$name-end.png" "file://$page#t=end" >/dev/null
    test -s "$work/$name-end.png"
    python3 "$root/contrib/browser/check_page.py" "$page" "$work/$name-end.html" \
        "$work/$name-play.html" "$log"
done
echo "contrib/browser/test.sh: ok (screenshots in $work)"
