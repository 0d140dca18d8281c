#!/usr/bin/python3
"""The plan viewer in a real browser: Debian's headless chromium driven by selenium against a real sgplan-server.

The server runs with a bearer token and its HTTP door on a free loopback port. The test loads the demo building,
compiles a two-floor mission over HTTP, then in the page: gives the token, picks the scene, sees TranslateMission's
error without an LLM, compiles the same formula, clicks a start on the map and waits for OPTIMAL. It checks that the
path is drawn on both floors, that the plot has points, that the rooms entered and the remaining mission are listed,
that no two room labels overlap and none leaves its room (at two zoom levels, on every floor), and that no request
left the loopback host. It saves a screenshot into the working directory and prints its path.

    viewer_browser_test.py --server build/bin/sgplan-server --cli build/bin/sgplan

Fails, never skips, when chromium or chromedriver is missing.
"""

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

from selenium import webdriver
from selenium.common.exceptions import TimeoutException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.actions.wheel_input import ScrollOrigin
from selenium.webdriver.common.by import By
from selenium.webdriver.support import expected_conditions
from selenium.webdriver.support.select import Select
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = "/usr/bin/chromium"
CHROMEDRIVER = "/usr/bin/chromedriver"
TOKEN = "viewer-browser-test-token-0123456789"
SCREENSHOT = "viewer_browser_test.png"
ARGS = None  # set in main

# Every visible room label's box and its room's outline on the shown floor, in the map's coordinates: for the
# overlap and overflow checks, computed in the page by getBBox.
LABEL_BOXES_JS = """
const svg = document.querySelector('svg.map:not([hidden])');
const outlines = {};
for (const room of svg.querySelectorAll('.room')) {
  outlines[room.dataset.roomId] = room.getAttribute('points').trim().split(/\\s+/).map(p => p.split(',').map(Number));
}
return [...svg.querySelectorAll('text.room-label')].map(t => {
  const b = t.getBBox();
  return {room: t.dataset.roomId, text: t.firstChild.data, x: b.x, y: b.y, w: b.width, h: b.height,
          outline: outlines[t.dataset.roomId]};
});
"""

# Screen position of a map point (metres) on the shown floor, relative to the map element's centre.
SCREEN_OFFSET_JS = """
const [x, y] = arguments;
const svg = document.querySelector('svg.map:not([hidden])');
const p = svg.createSVGPoint();
p.x = x; p.y = -y;
const s = p.matrixTransform(svg.getScreenCTM());
const r = svg.getBoundingClientRect();
return [s.x - (r.left + r.width / 2), s.y - (r.top + r.height / 2)];
"""


def point_in_polygon(x, y, polygon):
    inside = False
    j = len(polygon) - 1
    for i in range(len(polygon)):
        xi, yi = polygon[i]
        xj, yj = polygon[j]
        if (yi > y) != (yj > y) and x < (xj - xi) * (y - yi) / (yj - yi) + xi:
            inside = not inside
        j = i
    return inside


def boxes_overlap(a, b):
    return a["x"] < b["x"] + b["w"] and b["x"] < a["x"] + a["w"] and a["y"] < b["y"] + b["h"] and b["y"] < a["y"] + a["h"]


class Server:
    """sgplan-server on free loopback ports with a token; its log is kept for failures."""

    def __init__(self, binary, data_root):
        env = dict(os.environ, SGPLAN_AUTH_TOKENS=TOKEN)
        self.process = subprocess.Popen(
            [binary, "--listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:0", "--data-root", data_root],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
        self.log = []
        self.port = None
        found = threading.Event()

        def drain():
            for line in self.process.stderr:
                self.log.append(line)
                match = re.search(r'msg="serving http" .*port=(\d+)', line)
                if match:
                    self.port = int(match.group(1))
                    found.set()
            found.set()

        threading.Thread(target=drain, daemon=True).start()
        if not found.wait(120) or self.port is None:
            self.stop()
            raise RuntimeError("sgplan-server did not serve HTTP:\n" + "".join(self.log))

    def url(self, path=""):
        return f"http://127.0.0.1:{self.port}{path}"

    def call(self, method, body):
        request = urllib.request.Request(self.url(f"/v1/{method}"), data=json.dumps(body).encode(), method="POST",
                                         headers={"Content-Type": "application/json",
                                                  "Authorization": f"Bearer {TOKEN}"})
        try:
            with urllib.request.urlopen(request, timeout=120) as response:
                return json.load(response)
        except urllib.error.HTTPError as err:
            raise AssertionError(f"{method}: HTTP {err.code}: {err.read().decode(errors='replace')}") from err

    def stop(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(30)
            except subprocess.TimeoutExpired:
                self.process.kill()


def new_browser(profile_dir):
    for path, package in ((CHROMIUM, "chromium"), (CHROMEDRIVER, "chromium-driver")):
        if not os.access(path, os.X_OK):
            raise RuntimeError(f"{path} is missing: install the Debian package {package} (scripts/install-deps.sh)")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                 "--window-size=1600,1000", "--no-first-run", "--no-default-browser-check",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-extensions", "--disable-default-apps", "--disable-domain-reliability",
                 "--disable-client-side-phishing-detection", "--metrics-recording-only",
                 # Anything not for loopback goes to a closed port: nothing leaves this machine whatever happens.
                 "--proxy-server=http://127.0.0.1:9", "--proxy-bypass-list=127.0.0.1;localhost",
                 f"--user-data-dir={profile_dir}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"performance": "ALL", "browser": "ALL"})
    return webdriver.Chrome(service=Service(executable_path=CHROMEDRIVER), options=options)


class ViewerBrowserTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.scratch = tempfile.mkdtemp(prefix="sgplan-viewer-")
        scene = os.path.join(cls.scratch, "demo_scene.pb")
        subprocess.run([ARGS.cli, "scene", "generate", "--demo", scene], check=True, capture_output=True)
        cls.server = Server(ARGS.server, cls.scratch)
        try:
            cls.server.call("LoadScene", {"sceneId": "demo", "path": scene})
            cls.map = cls.server.call("GetSceneMap", {"sceneId": "demo"})
            cls.browser = new_browser(os.path.join(cls.scratch, "profile"))
        except Exception:
            cls.server.stop()
            print("".join(cls.server.log), file=sys.stderr)
            raise
        cls.browser.set_script_timeout(60)

    @classmethod
    def tearDownClass(cls):
        cls.browser.quit()
        cls.server.stop()
        shutil.rmtree(cls.scratch, ignore_errors=True)

    def setUp(self):
        # Each test starts from a fresh page without a token.
        self.browser.get(self.server.url("/"))
        self.browser.execute_script("sessionStorage.clear()")
        self.browser.get(self.server.url("/"))
        self.browser.get_log("performance")  # only this test's requests and console lines are checked
        self.browser.get_log("browser")

    def wait(self, condition, seconds=60, what="the page"):
        try:
            return WebDriverWait(self.browser, seconds, poll_frequency=0.1).until(condition)
        except TimeoutException:
            self.fail(f"timed out waiting for {what}; page says: {self.browser.find_element(By.TAG_NAME, 'body').text}")

    def floor_rooms(self, floor):
        """The floor's rooms but its corridor (the demo's rooms open onto it), in id order."""
        return [r for r in floor["rooms"] if r["name"] != "corridor"]

    def check_labels(self, where):
        labels = self.browser.execute_script(LABEL_BOXES_JS)
        self.assertTrue(labels, f"no room label shown ({where})")
        for i, a in enumerate(labels):
            self.assertIsNotNone(a["outline"], f"label {a['text']} has no room ({where})")
            for x, y in ((a["x"], a["y"]), (a["x"] + a["w"], a["y"]), (a["x"], a["y"] + a["h"]),
                         (a["x"] + a["w"], a["y"] + a["h"])):
                self.assertTrue(point_in_polygon(x, y, a["outline"]),
                                f"label '{a['text']}' leaves room {a['room']} at ({x:.2f}, {y:.2f}) ({where})")
            for b in labels[i + 1:]:
                self.assertFalse(boxes_overlap(a, b), f"labels '{a['text']}' and '{b['text']}' overlap ({where})")
        return labels

    def click_map_at(self, x, y):
        svg = self.browser.find_element(By.CSS_SELECTOR, "svg.map:not([hidden])")
        dx, dy = self.browser.execute_script(SCREEN_OFFSET_JS, x, y)
        ActionChains(self.browser).move_to_element_with_offset(svg, round(dx), round(dy)).click().perform()

    def show_floor(self, floor_id):
        self.browser.find_element(By.CSS_SELECTOR, f'#floor-tabs button[data-floor-id="{floor_id}"]').click()
        self.wait(lambda d: d.find_element(By.CSS_SELECTOR, f'svg.map[data-floor-id="{floor_id}"]').is_displayed(),
                  what=f"floor {floor_id}")

    def requests_made(self):
        urls = []
        for entry in self.browser.get_log("performance"):
            message = json.loads(entry["message"])["message"]
            if message.get("method") == "Network.requestWillBeSent":
                urls.append(message["params"]["request"]["url"])
        return urls

    def open_scene(self, scene_id, floors):
        b = self.browser
        b.find_element(By.ID, "token").send_keys(TOKEN)
        b.find_element(By.ID, "scene-refresh").click()
        self.wait(lambda d: d.find_elements(By.CSS_SELECTOR, f'#scene-select option[value="{scene_id}"]'),
                  what="the scene list")
        Select(b.find_element(By.ID, "scene-select")).select_by_value(scene_id)
        self.wait(lambda d: d.find_element(By.ID, "maps").get_attribute("data-scene-id") == scene_id
                  and len(d.find_elements(By.CSS_SELECTOR, "svg.map")) == floors, what="the floor maps")
        self.wait(lambda d: d.find_elements(By.CSS_SELECTOR, "svg.map:not([hidden]) text.room-label"),
                  what="room labels")

    def test_a_half_million_node_building_is_drawn_with_few_elements_and_clear_labels_and_stops(self):
        scene = os.path.join(self.scratch, "big.pb")
        subprocess.run([ARGS.cli, "scene", "generate", "--nodes", "520000", scene], check=True, capture_output=True)
        # Loaded by the page's own form, from its server-side path; the page then shows it.
        b = self.browser
        b.find_element(By.ID, "token").send_keys(TOKEN)
        b.find_element(By.ID, "load-path").send_keys(scene)
        b.find_element(By.ID, "load-id").send_keys("big")
        b.find_element(By.ID, "load-submit").click()
        self.wait(lambda d: d.find_element(By.ID, "maps").get_attribute("data-scene-id") == "big"
                  and "map in" in d.find_element(By.ID, "scene-info").text, 240, what="the loaded scene's map")
        self.assertEqual(Select(b.find_element(By.ID, "scene-select")).first_selected_option.get_attribute("value"),
                         "big")
        info = self.server.call("GetScene", {"sceneId": "big"})
        self.assertGreater(int(info["numNodes"]), 500000)
        self.assertEqual(len(b.find_elements(By.CSS_SELECTOR, "svg.map")), info["numFloors"])
        print(self.browser.find_element(By.ID, "scene-info").text)
        for tab in self.browser.find_elements(By.CSS_SELECTOR, "#floor-tabs button"):
            tab.click()
            time.sleep(0.3)
            elements = self.browser.execute_script(
                "return document.querySelector('svg.map:not([hidden])').querySelectorAll('*').length")
            self.assertLess(elements, 1000, "the map's elements grow with the scene's nodes")
            self.assertEqual(len(self.browser.find_elements(By.CSS_SELECTOR,
                                                            "svg.map:not([hidden]) image.free-space")), 1)
            labels = self.check_labels(f"{tab.text}, whole floor")
            print(f"{tab.text}: {elements} SVG elements, {len(labels)} labels")
        self.stop_a_long_plan("big")
        path = os.path.join(os.getcwd(), "viewer_browser_test_big.png")
        self.assertTrue(self.browser.save_screenshot(path))
        print(f"screenshot: {path}")

    def stop_a_long_plan(self, scene_id):
        """A mission over ten objects in any order on the big building takes seconds: Stop ends it, and the server
        stops planning (its slot is free again)."""
        b = self.browser
        floors = self.server.call("GetSceneMap", {"sceneId": scene_id})["floors"]
        objects = [o for floor in floors for o in floor["objects"]]
        chosen = [objects[(2 * i + 1) * len(objects) // 20] for i in range(10)]
        b.find_element(By.ID, "mission-input").send_keys(
            " & ".join(f"F reach(object_{o['objectId']})" for o in chosen))
        b.find_element(By.ID, "mission-submit").click()
        self.wait(lambda d: d.find_elements(By.CSS_SELECTOR, "#remaining li"), 120, what="the long mission")
        Select(b.find_element(By.ID, "config")).select_by_value("ASTAR")
        self.show_floor(floors[0]["floorId"])
        room = self.floor_rooms(floors[0])[0]
        self.click_map_at(room["labelAnchor"]["x"], room["labelAnchor"]["y"])
        self.wait(lambda d: d.find_element(By.ID, "plan-status").get_attribute("data-status") in ("running", "IMPROVED")
                  and d.find_element(By.ID, "stop").is_enabled(), what="the plan to start")
        self.wait(lambda d: int(self.server.call("GetStats", {})["plansRunning"]) == 1, what="the plan on the server")
        b.find_element(By.ID, "stop").click()
        self.wait(lambda d: d.find_element(By.ID, "plan-status").get_attribute("data-final") == "true",
                  what="the stopped plan")
        self.assertEqual(b.find_element(By.ID, "plan-status").get_attribute("data-status"), "CANCELLED")
        self.assertFalse(b.find_element(By.ID, "stop").is_enabled())
        self.wait(lambda d: int(self.server.call("GetStats", {})["plansRunning"]) == 0, 30,
                  what="the server to cancel the plan")

    def test_a_plan_from_a_clicked_start_streams_to_optimal_with_everything_drawn(self):
        floors = self.map["floors"]
        self.assertGreaterEqual(len(floors), 2, "the demo has two floors")
        first, second = self.floor_rooms(floors[0])[0], self.floor_rooms(floors[1])[-1]
        formula = f"F (enter(room_{first['roomId']}) & F enter(room_{second['roomId']}))"
        compiled = self.server.call("CompileMission", {"sceneId": "demo", "missionId": "over-http",
                                                       "formula": formula})
        b = self.browser
        # Without the token the page says the server wants one; with it, the scene list comes.
        self.wait(lambda d: "token" in d.find_element(By.ID, "message").text, what="the token hint")
        self.open_scene("demo", len(floors))

        # Text needs an LLM, which this server has not: the page says so.
        b.find_element(By.CSS_SELECTOR, 'input[name="mission-mode"][value="text"]').click()
        b.find_element(By.ID, "mission-input").send_keys("go to the kitchen")
        b.find_element(By.ID, "mission-submit").click()
        error = self.wait(lambda d: d.find_elements(By.CSS_SELECTOR, "#mission-info .error-text"),
                          what="TranslateMission's error")[0].text
        self.assertIn("no LLM configured", error)
        self.assertIn("TranslateMission needs an LLM endpoint", error)  # the server's own words

        # The formula, compiled by the page.
        b.find_element(By.CSS_SELECTOR, 'input[name="mission-mode"][value="formula"]').click()
        b.find_element(By.ID, "mission-input").clear()
        b.find_element(By.ID, "mission-input").send_keys(formula)
        b.find_element(By.ID, "mission-id").send_keys("from-page")
        b.find_element(By.ID, "mission-submit").click()
        self.wait(lambda d: len(d.find_elements(By.CSS_SELECTOR, "#remaining li")) == compiled["automatonStates"],
                  what="the remaining mission per automaton state")
        self.assertIn(compiled["formulaInfix"], b.find_element(By.ID, "mission-info").text)
        Select(b.find_element(By.ID, "config")).select_by_value("NO_LLM")

        # A start in a first-floor room, a metre beside its label (its anchor is the node nearest its middle), clicked
        # on the map: the server snaps it to the nearest node.
        start_room = self.floor_rooms(floors[0])[-1]
        self.click_map_at(start_room["labelAnchor"]["x"] - 1.0, start_room["labelAnchor"]["y"])
        self.wait(lambda d: d.find_element(By.ID, "plan-status").get_attribute("data-final") == "true", 120,
                  what="the end of the plan")
        status = b.find_element(By.ID, "plan-status")
        self.assertEqual(status.get_attribute("data-status"), "OPTIMAL", status.text)

        for floor in floors[:2]:  # the mission's path goes through both floors: a part on each
            lines = b.find_elements(By.CSS_SELECTOR,
                                    f'svg.map[data-floor-id="{floor["floorId"]}"] g.plan-path.current polyline')
            self.assertTrue(lines, f"no path on floor {floor['name']}")
            self.assertGreaterEqual(len(lines[0].get_attribute("points").split()), 2)
        self.assertEqual(len(b.find_elements(By.CSS_SELECTOR, "#floor-tabs button.on-path")), 2)
        self.assertTrue(b.find_elements(By.CSS_SELECTOR, "#plot circle.cost"), "no cost point in the plot")
        self.assertTrue(b.find_elements(By.CSS_SELECTOR, "#plot circle.bound"), "no bound point in the plot")
        entered = [li.text for li in b.find_elements(By.CSS_SELECTOR, "#rooms-entered li")]
        self.assertTrue(entered, "no room entered")
        self.assertTrue(entered[0].startswith(start_room["name"]), entered)
        self.assertTrue(any(e.startswith(second["name"]) for e in entered), (second["name"], entered))
        current = b.find_elements(By.CSS_SELECTOR, "#remaining li.current")
        self.assertEqual(len(current), 1, "one automaton state is the current waypoint's")

        # Labels: at the first view and zoomed in, on every floor.
        for floor in floors:
            self.show_floor(floor["floorId"])
            shown = self.check_labels(f"{floor['name']}, whole floor")
            svg = b.find_element(By.CSS_SELECTOR, "svg.map:not([hidden])")
            ActionChains(b).scroll_from_origin(ScrollOrigin.from_element(svg), 0, -400).perform()
            time.sleep(0.5)  # the labels are laid out again after the zoom settles
            zoomed = self.check_labels(f"{floor['name']}, zoomed in")
            self.assertGreaterEqual(sum(len(l["text"]) for l in zoomed), 1)
            print(f"{floor['name']}: {len(shown)} labels, {len(zoomed)} zoomed in")
        self.show_floor(floors[0]["floorId"])
        b.find_element(By.ID, "fit").click()
        time.sleep(0.3)

        urls = self.requests_made()
        self.assertTrue(any(u.endswith("/v1/Plan") for u in urls), urls)
        # The browser's own pages (the blank tab it starts with) are no network; every other request is this server's.
        outside = [u for u in urls if not u.startswith((self.server.url("/"), "data:", "blob:", "about:", "chrome:",
                                                        "chrome-untrusted:"))]
        self.assertEqual(outside, [], "requests that left the loopback host")
        page = [u for u in urls if u.startswith(self.server.url("/"))]
        print(f"{len(page)} requests, all to {self.server.url('/')}")
        # The two refusals the test asked for (no token yet, no LLM) are the only errors the console may show.
        expected = (re.compile(r"/v1/ListScenes - .* status of 401"), re.compile(r"/v1/TranslateMission - .* of 400"))
        severe = [e for e in b.get_log("browser")
                  if e["level"] == "SEVERE" and not any(p.search(e["message"]) for p in expected)]
        self.assertEqual(severe, [], "errors in the page's console")

        path = os.path.join(os.getcwd(), SCREENSHOT)
        self.assertTrue(b.save_screenshot(path))
        print(f"screenshot: {path}")


def main():
    global ARGS
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", required=True, help="the sgplan-server binary")
    parser.add_argument("--cli", required=True, help="the sgplan binary")
    ARGS, rest = parser.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
