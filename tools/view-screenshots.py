#!/usr/bin/python3
"""Takes docs/'s pictures of `swarmctl view` with headless Chromium: a live
16-robot maze (`swarmctl run --view`, mid-run), the replay of that run at its
end, and the projector mode of the replay.

usage: /usr/bin/python3 tools/view-screenshots.py [--bin build/bin] [--out docs/figures] [--domain 231]
Needs chromium, chromium-driver and python3-selenium (tools/install-deps.sh).
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service


def browser(width, height):
    opts = Options()
    opts.binary_location = "/usr/bin/chromium"
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
              f"--window-size={width},{height}", "--hide-scrollbars"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=opts)


def wait(predicate, timeout_s):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/bin")
    ap.add_argument("--out", default="docs/figures")
    ap.add_argument("--domain", default="231")
    ap.add_argument("--mission", default="missions/maze.json")
    a = ap.parse_args()
    swarmctl = os.path.join(a.bin, "swarmctl")
    os.makedirs(a.out, exist_ok=True)
    work = tempfile.mkdtemp(prefix="view-shots-")
    run_dir = os.path.join(work, "maze-16-seed1")
    run = subprocess.Popen([swarmctl, "run", "--mission", a.mission, "--robots", "16", "--seed", "1",
                            "--domain", a.domain, "--out", run_dir, "--speed", "4", "--view",
                            "--view-listen", "127.0.0.1:0", "--view-linger-s", "2", "--quiet"],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    url = None
    while url is None:
        line = run.stderr.readline()
        if not line:
            sys.exit("swarmctl run printed no URL")
        m = re.search(r"run: view at (http://\S+)", line)
        url = m.group(1) if m else None
    d = browser(1400, 760)
    d.get(url)
    # Mid-run: about half the walls built, and a proof line on the page.
    wait(lambda: d.execute_script(
        "const v = window.swarmView; return v && v.robots.length === 16 && "
        "v.robots.filter(r => r.state === 'stopped').length >= 7 && "
        "document.querySelectorAll('#lines line.exchange').length > 0;"), 600)
    d.save_screenshot(os.path.join(a.out, "view-live-maze.png"))
    d.quit()
    run.wait(timeout=900)
    replay = subprocess.Popen([swarmctl, "view", run_dir, "--listen", "127.0.0.1:0", "--json", "--mission", a.mission],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    rurl = json.loads(replay.stdout.readline())["url"]
    d = browser(1400, 760)
    d.get(rurl)
    wait(lambda: d.execute_script("return window.swarmView && window.swarmView.replay"), 10)
    d.execute_script("window.swarmView.control('speed', 64)")
    wait(lambda: d.execute_script("const r = window.swarmView.replay; return r.position_ms === r.end_ms;"), 300)
    time.sleep(0.5)
    d.save_screenshot(os.path.join(a.out, "view-replay-maze.png"))
    d.quit()
    d = browser(1024, 768)
    d.get(rurl + "?projector=1")
    wait(lambda: d.execute_script("return window.swarmView && window.swarmView.robots.length === 16"), 10)
    time.sleep(0.5)
    d.save_screenshot(os.path.join(a.out, "view-projector-maze.png"))
    d.quit()
    replay.send_signal(signal.SIGINT)
    replay.wait(timeout=20)
    print(f"wrote {a.out}/view-live-maze.png, view-replay-maze.png, view-projector-maze.png (run in {run_dir})")


if __name__ == "__main__":
    main()
