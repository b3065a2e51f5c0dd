"""Checks what headless Chromium rendered of a plan's HTML animation (`datamule plan`/`draw`,
crates/cli/src/animation.rs), from the DOM it dumped.

    python3 check_page.py PAGE.html END_DOM.html PLAY_DOM.html CONSOLE.log

- END_DOM is the page opened at `#t=end`: the counter reads "N of N sensor nodes read" (every
  sensor node of the plan), the clock the plan's full time, and each robot's marker sits where
  its last segment ends, on its end node's circle (within a pixel);
- PLAY_DOM is the page left playing for a few seconds of virtual time: the clock has moved;
- CONSOLE is Chromium's log: no console message at all (no error, no uncaught exception).

Standard library only. Exits non-zero naming the page and what is wrong.
"""

import json
import math
import re
import sys
from html.parser import HTMLParser


class Dom(HTMLParser):
    """The animation layer's circles, the counter, the clock and the plan data."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.in_layer = 0
        self.circles = []
        self.ids = {}
        self.current = None
        self.data = ""

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "g" and attrs.get("id") == "animation":
            self.in_layer = 1
        elif self.in_layer and tag == "g":
            self.in_layer += 1
        if self.in_layer and tag == "circle":
            self.circles.append(attrs)
        if attrs.get("id") in {"done", "clock", "plan-data"}:
            self.current = attrs["id"]
            self.ids[self.current] = ""

    def handle_endtag(self, tag):
        if self.in_layer and tag == "g":
            self.in_layer -= 1
        if tag in {"span", "script"}:
            self.current = None

    def handle_data(self, data):
        if self.current:
            self.ids[self.current] += data


def fail(page, message):
    print(f"check_page: {page}: {message}", file=sys.stderr)
    sys.exit(1)


def parse(path):
    dom = Dom()
    with open(path, encoding="utf-8") as f:
        dom.feed(f.read())
    return dom


def end_point(segment):
    kind, _, _, a, b, c, d, e = segment
    if kind == 0:
        return c, d
    return a + c * math.cos(d + e), b + c * math.sin(d + e)


def main():
    page, end_dom, play_dom, console = sys.argv[1:5]
    source = parse(page)
    data = json.loads(source.ids["plan-data"])
    sensors = sum(1 for n in data["nodes"] if not n["end"])
    end = parse(end_dom)
    if "plan-data" not in end.ids or not end.circles:
        fail(page, "the dumped DOM has no animation layer: the script did not run")
    want = f"{sensors} of {sensors} sensor nodes read"
    if end.ids.get("done", "").strip() != want:
        fail(page, f"at the end the counter reads {end.ids.get('done')!r}, expected {want!r}")
    clock = end.ids.get("clock", "")
    if clock.strip() != f"t = {data['t_end']:.1f} s":
        fail(page, f"at the end the clock reads {clock!r}, the plan lasts {data['t_end']} s")
    px = lambda x, y: (data["margin"] + x * data["scale"], data["margin"] + (data["height"] - y) * data["scale"])
    robots = [c for c in end.circles if c.get("r") == "6"]
    if len(robots) != len(data["agents"]):
        fail(page, f"{len(robots)} robot markers for {len(data['agents'])} robots")
    ends = [n for n in data["nodes"] if n["end"]]
    for k, (agent, marker) in enumerate(zip(data["agents"], robots), start=1):
        x, y = float(marker["cx"]), float(marker["cy"])
        wx, wy = px(*end_point(agent["segments"][-1]))
        if math.hypot(x - wx, y - wy) > 1.0:
            fail(page, f"robot {k} ends at pixel ({x:.1f}, {y:.1f}), its path at ({wx:.1f}, {wy:.1f})")
        gaps = [abs(math.hypot(x - px(*n["center"])[0], y - px(*n["center"])[1]) - n["radius"] * data["scale"])
                for n in ends]
        if min(gaps) > 1.0:
            fail(page, f"robot {k} does not end on an end node's circle ({min(gaps):.1f} px off)")
    played = parse(play_dom).ids.get("clock", "")
    match = re.fullmatch(r"t = ([0-9.]+) s", played.strip())
    if not match or float(match.group(1)) <= 0:
        fail(page, f"left playing, the clock reads {played!r}: the animation did not run")
    with open(console, encoding="utf-8", errors="replace") as f:
        # Chromium logs every console message (console.error's level is not shown) and every
        # uncaught exception as `INFO:CONSOLE`; the page logs nothing, so any line is a failure.
        errors = [line.strip() for line in f if ":CONSOLE" in line]
    if errors:
        fail(page, "console errors:\n" + "\n".join(errors))
    print(f"{page}: {want}, {len(robots)} robots at their end nodes, played to "
          f"{match.group(1)} s, no console errors")


if __name__ == "__main__":
    main()
