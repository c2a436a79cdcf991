#!/usr/bin/python3
"""sam_viewer in a real browser: headless Chromium through chromedriver (python3-selenium).

Starts sam_env_server and sam_viewer (with a tiny untrained policy as its model) on free ports
(with a token, which the viewer must pass on), opens the page and checks from its layout that the
scene from above and the Q map lie in the first 1400 x 900 viewport, the state channels below
them; clicks a pixel of the first state channel, and checks that the server stepped with action
row * 96 + col (the page's step counter and last action, the viewer's /api/state, the robot's pose
from the server's GetScene) and that the pictures were reloaded; then resets with a seed from the
page. Saves a screenshot of the page.

Exit 77 (ctest SKIP_RETURN_CODE) only when chromium, chromedriver or selenium is missing.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

SKIP = 77
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:
    print("SKIP: python3-selenium is not installed")
    sys.exit(SKIP)


def start(command, ready_prefix, env, timeout=20.0):
    """Starts a process and returns (process, the rest of its ready line)."""
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    found = []

    def read():
        for line in process.stdout:
            if line.startswith(ready_prefix) and not found:
                found.append(line[len(ready_prefix):].strip())

    threading.Thread(target=read, daemon=True).start()
    threading.Thread(target=lambda: [None for _ in process.stderr], daemon=True).start()
    deadline = time.time() + timeout
    while not found:
        if process.poll() is not None:
            raise RuntimeError(f"{command[0]} exited with {process.returncode} before it was ready")
        if time.time() > deadline:
            process.kill()
            raise RuntimeError(f"{command[0]} was not ready within {timeout} s")
        time.sleep(0.05)
    return process, found[0]


def get_state(base):
    with urllib.request.urlopen(base + "api/state", timeout=10) as response:
        return json.load(response)


def check(condition, message):
    if not condition:
        raise AssertionError(message)


FIRST_VIEWPORT = (1400, 900)


def check_what_matters_is_on_top(driver):
    """The scene and the Q map inside the first FIRST_VIEWPORT of the page, unscrolled; every
    state channel below both."""
    width, height = FIRST_VIEWPORT
    driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                           {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})
    try:
        layout = driver.execute_script(
            "window.scrollTo(0, 0);"
            " const box = (id) => { const r = document.getElementById(id).getBoundingClientRect();"
            "   return [r.left, r.top, r.right, r.bottom]; };"
            " return {viewport: [window.innerWidth, window.innerHeight], scene: box('scene'), qmap: box('qmap'),"
            "   channels: Array.from(document.querySelectorAll('img.channel'), (i) => box(i.id))};")
        check(layout["viewport"] == [width, height], f"the viewport is {layout['viewport']}, not {FIRST_VIEWPORT}")
        for name in ("scene", "qmap"):
            left, top, right, bottom = layout[name]
            check(right - left > 100 and bottom - top > 100, f"the {name} is shown: {layout[name]}")
            check(left >= 0 and top >= 0 and right <= width and bottom <= height,
                  f"the {name} {layout[name]} lies inside the first {width}x{height} viewport")
        pictures_bottom = max(layout["scene"][3], layout["qmap"][3])
        check(len(layout["channels"]) == 4 and all(top >= pictures_bottom for _, top, _, _ in layout["channels"]),
              f"the state channels {layout['channels']} lie below the scene and the Q map (bottom {pictures_bottom})")
        return layout
    finally:
        driver.execute_cdp_cmd("Emulation.clearDeviceMetricsOverride", {})


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server-binary", required=True)
    parser.add_argument("--viewer-binary", required=True)
    parser.add_argument("--policy-writer", required=True, help="sam_viewer_write_tiny_policy: the model to load")
    parser.add_argument("--screenshot", required=True)
    args = parser.parse_args()
    for path in (CHROMIUM, CHROMEDRIVER):
        if not os.access(path, os.X_OK):
            print(f"SKIP: {path} is missing (apt-get install chromium chromium-driver)")
            return SKIP

    env = dict(os.environ, SAM_TOKEN="browser-test-token")
    processes = []
    driver = None
    profile = tempfile.mkdtemp(prefix="sam_viewer_chromium_")
    policy = os.path.join(profile, "tiny_policy.pt")
    try:
        subprocess.run([args.policy_writer, policy], check=True, timeout=60)
        server, address = start([args.server_binary, "--port", "0", "--env", "SmallEmpty", "--threads", "1",
                                 "--stats-interval", "0"], "sam_env_server ready on ", env)
        processes.append(server)
        # Bad input exits 2 (docs/ERRORS.md): a room the server does not serve, a --server that is not host:port.
        for bad, named in ((["--server", address, "--env", "NoSuchRoom"], "NoSuchRoom"),
                           (["--server", "no-port-here"], "no-port-here")):
            result = subprocess.run([args.viewer_binary, "--port", "0"] + bad, capture_output=True, text=True, env=env,
                                    timeout=60)
            check(result.returncode == 2,
                  f"sam_viewer {' '.join(bad)} exits 2, not {result.returncode}: {result.stderr[-500:]}")
            check(named in result.stderr, f"sam_viewer {' '.join(bad)} names '{named}': {result.stderr[-500:]}")
        viewer, base = start([args.viewer_binary, "--server", address, "--port", "0", "--seed", "3",
                              "--model", policy], "sam_viewer ready on ", env)
        processes.append(viewer)
        check(base.startswith("http://127.0.0.1:"), f"the viewer binds to 127.0.0.1 by default, not {base}")
        before = get_state(base)
        check(before["total_steps"] == 0 and before["robot"] is not None, f"a fresh episode with a scene: {before}")

        options = webdriver.ChromeOptions()
        options.binary_location = CHROMIUM
        for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                     "--window-size=1700,1400", f"--user-data-dir={profile}"):
            options.add_argument(flag)
        driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        driver.set_page_load_timeout(20)
        driver.get(base)
        wait = WebDriverWait(driver, 15, poll_frequency=0.05)

        def loaded(element_id):
            return driver.execute_script(
                "const i = document.getElementById(arguments[0]);"
                " return i !== null && i.complete && i.naturalWidth > 0 ? i.src : null;", element_id)

        first_src = wait.until(lambda d: loaded("channel-0"))
        wait.until(lambda d: loaded("scene") and loaded("qmap"))
        layout = check_what_matters_is_on_top(driver)
        channel = driver.find_element(By.ID, "channel-0")
        picture_before = channel.screenshot_as_png

        # Click the centre of state pixel (row, col); Selenium offsets are from the element's centre.
        row, col = 30, 62
        size = channel.size
        x = (col + 0.5) * size["width"] / 96 - size["width"] / 2
        y = (row + 0.5) * size["height"] / 96 - size["height"] / 2
        ActionChains(driver).move_to_element_with_offset(channel, x, y).click().perform()
        action = row * 96 + col

        wait.until(lambda d: d.find_element(By.ID, "steps").text == "1")
        last = driver.find_element(By.ID, "last-action").text
        check(last == f"pixel ({row}, {col}) = action {action}", f"the page's last action: {last!r}")
        after = get_state(base)
        check(after["last_action"]["action"] == action, f"the viewer stepped with {after['last_action']}")
        check(after["info"]["steps"] == 1, f"the server counts one step: {after['info']}")
        check(after["robot"] != before["robot"], "the robot did not move on the server")
        check(after["error"] is None, f"an error: {after['error']}")

        # The pictures were reloaded for the new state and show something else.
        new_src = wait.until(lambda d: (lambda s: s if s and s != first_src else None)(loaded("channel-0")))
        check(f"v={after['version']}" in new_src, f"channel 0 shows {new_src}, the state is {after['version']}")
        wait.until(lambda d: loaded("scene"))
        check(channel.screenshot_as_png != picture_before, "the state picture did not change")

        # A second click, then a reset with a seed typed into the page.
        ActionChains(driver).move_to_element_with_offset(channel, 0, -size["height"] / 4).click().perform()
        wait.until(lambda d: d.find_element(By.ID, "steps").text == "2")
        time.sleep(0.4)  # let the pictures of step 2 load for the screenshot
        os.makedirs(os.path.dirname(os.path.abspath(args.screenshot)), exist_ok=True)
        driver.save_screenshot(args.screenshot)

        driver.find_element(By.ID, "seed").send_keys("5")
        driver.find_element(By.ID, "reset").click()
        wait.until(lambda d: d.find_element(By.ID, "episode").text == "2 (seed 5)")
        check(driver.find_element(By.ID, "steps").text == "0", "the step counter after the reset")
        reset = get_state(base)
        check(reset["episode_seed"] == 5 and reset["total_steps"] == 2 and reset["info"] is None, f"after reset: {reset}")
        print(f"OK: scene {layout['scene']} and Q map {layout['qmap']} in the first {FIRST_VIEWPORT} viewport; "
              f"clicked ({row}, {col}) -> action {action}; screenshot {args.screenshot}")
        return 0
    finally:
        if driver is not None:
            driver.quit()
        for process in reversed(processes):
            process.terminate()
            try:
                process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                process.kill()
        shutil.rmtree(profile, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
