"""The workbench in a real browser: headless Chromium (Debian's, /usr/bin/chromium) driven by
Playwright, against the `kbreg serve --http` that `.ci/run` starts (KBREG_HTTP; KBREG_BIN for
a second server with tokens). Each test works on agents of its own (forks it makes and
deletes), saves a screenshot under $KBREG_SCREENSHOTS, and the last checks the page's
accessibility basics: every control named, keyboard navigation.
"""

import json
import os
import subprocess
import tempfile
import urllib.request
from pathlib import Path

import pytest
from playwright.sync_api import expect, sync_playwright

HTTP = os.environ.get("KBREG_HTTP", "127.0.0.1:7878")
BASE = f"http://{HTTP}"
SHOTS = Path(os.environ.get("KBREG_SCREENSHOTS", "target/workbench-screenshots"))
CHROMIUM = os.environ.get("KBREG_CHROMIUM", "/usr/bin/chromium")
# a closed network: no background connections, no component updates (see the machine notes)
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def api(method, body, base=BASE, token=None):
    """A JSON API call: the decoded answer (raises on an HTTP error)."""
    headers = {"Content-Type": "application/json"}
    if token:
        headers["Authorization"] = f"Bearer {token}"
    request = urllib.request.Request(
        f"{base}/api/kbreg.v1.{method}", data=json.dumps(body).encode(), headers=headers
    )
    with urllib.request.urlopen(request, timeout=30) as r:
        return json.loads(r.read())


def fork(name, source):
    try:
        api("Agents/DeleteAgent", {"name": name})
    except urllib.error.HTTPError:
        pass
    api("Agents/CreateAgent", {"name": name, "forkOf": source})


def replace(agent, subject, predicate, value):
    change = {"replace": {"subject": subject, "predicate": predicate, "values": [{"entity": value}]}}
    return api("Facts/Update", {"agent": agent, "changes": [change]})


@pytest.fixture(scope="session")
def browser():
    SHOTS.mkdir(parents=True, exist_ok=True)
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    context = browser.new_context(viewport={"width": 1400, "height": 950}, accept_downloads=True)
    page = context.new_page()
    errors = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    yield page
    context.close()
    assert not errors, errors


@pytest.fixture
def agents():
    made = []

    def make(name, source):
        fork(name, source)
        made.append(name)
        return name

    yield make
    for name in made:
        api("Agents/DeleteAgent", {"name": name})


def open_page(page, tab=None, base=BASE):
    page.goto(f"{base}/" + (f"#{tab}" if tab else ""))
    expect(page.locator("#live")).to_have_class("live up", timeout=10_000)
    expect(page.locator("#agents li").first).to_be_visible()


def shot(page, name):
    path = SHOTS / f"{name}.png"
    page.screenshot(path=str(path), full_page=True)
    print(f"screenshot: {path}")


def test_a_query_shows_a_table_of_clickable_iris_a_graph_and_downloads(page):
    open_page(page)
    expect(page.locator("#sparql-target")).to_have_value("robot")
    page.click("#sparql-run")
    expect(page.locator("#sparql-status")).to_contain_text("rows on agent robot")
    cells = page.locator("#sparql-results td button.iri")
    expect(cells.filter(has_text=":C1").first).to_be_visible()
    expect(page.locator("#sparql-results th").first).to_have_text("?object")
    shot(page, "sparql-table")
    # an IRI opens what the agent believes of it
    cells.filter(has_text=":C1").first.click()
    expect(page.locator("#entity-title")).to_have_text("C1")
    expect(page.locator("#entity-body")).to_contain_text("isInArea")
    # the dataset, with a prefix the document declared nowhere: a syntax error is shown
    page.select_option("#sparql-example", label="How many facts each agent holds (every agent)")
    expect(page.locator("#sparql-target")).to_have_value("")
    page.click("#sparql-run")
    expect(page.locator("#sparql-status")).to_contain_text("on every agent")
    expect(page.locator("#sparql-results tbody tr")).to_have_count(len(api("Agents/ListAgents", {})["agents"]))
    # CONSTRUCT: a graph and its triples, downloadable as N-Triples
    page.select_option("#sparql-target", "robot")
    page.select_option("#sparql-example", label="The scene as a graph (CONSTRUCT)")
    page.click("#sparql-run")
    expect(page.locator("#sparql-status")).to_contain_text("triples on agent robot")
    expect(page.locator("#sparql-results .graph canvas").first).to_be_attached()
    expect(page.locator("#sparql-results tbody tr").first).to_be_visible()
    page.select_option("#sparql-format", label="N-Triples")
    with page.expect_download() as download:
        page.click("#sparql-download")
    text = Path(download.value.path()).read_text()
    assert "<http://kbreg.org/onto#isInArea>" in text, text[:500]
    shot(page, "sparql-graph")
    # a node of the graph opened by keyboard
    page.locator("#sparql-results .graph").focus()
    page.keyboard.press("Home")
    first = page.locator("#sparql-results .graph-focus").text_content().split(" (")[0]
    page.keyboard.press("Enter")
    expect(page.locator("#entity-title")).to_have_text(first.lstrip(":"))
    # a malformed query: the parser's message, with its position
    page.locator("#sparql-editor .cm-content").click()
    page.keyboard.press("Control+a")
    page.keyboard.type("SELECT ?x WHERE { ?x a")
    page.keyboard.press("Control+Enter")
    expect(page.locator("#sparql-status")).to_have_class("status error")
    expect(page.locator("#sparql-status")).to_contain_text("at line 1, column ")


def download(page, label):
    page.select_option("#sparql-format", label=label)
    with page.expect_download() as d:
        page.click("#sparql-download")
    return d.value.suggested_filename, Path(d.value.path()).read_text()


def test_results_download_in_the_w3c_formats(page):
    open_page(page)
    page.locator("#sparql-editor .cm-content").click()
    page.keyboard.press("Control+a")
    page.keyboard.type("SELECT ?area WHERE { :C8 :isInArea ?area }")
    page.click("#sparql-run")
    expect(page.locator("#sparql-results td")).to_have_text(":area_black")
    area = "http://kbreg.org/onto#area_black"
    name, text = download(page, "SPARQL JSON")
    assert name == "robot-query.json", name
    results = json.loads(text)
    assert results["head"]["vars"] == ["area"]
    assert results["results"]["bindings"] == [{"area": {"type": "uri", "value": area}}]
    name, text = download(page, "SPARQL XML")
    assert name.endswith(".srx")
    assert '<sparql xmlns="http://www.w3.org/2005/sparql-results#">' in text, text
    assert f"<uri>{area}</uri>" in text, text
    _, text = download(page, "CSV")
    assert text.splitlines() == ["area", area], text
    _, text = download(page, "TSV")
    assert text.splitlines() == ["?area", f"<{area}>"], text
    # a graph in Turtle: the prefixes declared, the fact there
    page.locator("#sparql-editor .cm-content").click()
    page.keyboard.press("Control+a")
    page.keyboard.type("CONSTRUCT { :C8 :isInArea ?area } WHERE { :C8 :isInArea ?area }")
    page.click("#sparql-run")
    expect(page.locator("#sparql-status")).to_contain_text("1 triple")
    name, text = download(page, "Turtle")
    assert name.endswith(".ttl")
    assert "@prefix" in text and "area_black" in text, text


def test_two_agents_side_by_side(page, agents):
    robot = agents("wb_robot", "robot")
    replace(robot, "C8", "isInArea", "area_red")
    open_page(page, "diff")
    page.select_option("#diff-first", robot)
    page.select_option("#diff-second", "human_0")
    page.click("#diff-run")
    expect(page.locator("#diff-status")).to_contain_text(f"only {robot} holds")
    page.locator("#diff-entities button", has_text="C8").click()
    detail = page.locator("#diff-detail")
    expect(detail.locator("h2")).to_have_text("C8")
    mine = detail.locator(".column").nth(0)
    theirs = detail.locator(".column").nth(1)
    # the direct fact REG compares on is marked; the lifted ones are not
    expect(mine.locator("li.used, li.usable").filter(has_text="isInArea area_red")).to_have_count(1)
    expect(theirs.locator("li.used, li.usable").filter(has_text="isInArea area_black")).to_have_count(1)
    expect(mine.locator("li.lifted").first).to_be_visible()
    # what REG makes of C8 in each agent's beliefs (in both, another red cube shares its area)
    expect(mine.locator(".said")).to_contain_text("cannot refer to it for wb_robot: 1 distractor left")
    expect(theirs.locator(".said")).to_contain_text("for human_0")
    shot(page, "diff")


def test_what_the_robot_would_say_to_each_hearer(page, agents):
    human = agents("wb_human", "human_0")
    open_page(page, "reg")
    hearers = page.locator("#reg-hearers input")
    for i in range(hearers.count()):
        box = hearers.nth(i)
        if box.get_attribute("value") not in ("robot", human):
            box.uncheck()
    page.locator("#reg-objects button", has_text="C2").first.click()
    cards = page.locator("#reg-answers article")
    expect(cards).to_have_count(2)
    card = page.locator("#reg-answers article", has_text=f"to {human}")
    expect(card.locator(".said")).to_contain_text("the red cube in the red area")
    expect(card).to_contain_text("search nodes")
    expect(card).to_contain_text(" ms")
    # the next-best expression
    card.get_by_role("button", name="Next-best expression").click()
    expect(card.locator(".alternatives li")).to_have_count(1)
    # a hypothetical change: C8 in the red area too
    page.fill("#reg-overlay", "= C8 isInArea area_red")
    page.click("#reg-run")
    expect(card.locator(".said").first).to_contain_text("the cube with the digit 1 in the red area")
    expect(card).to_contain_text("hypothetical change")
    shot(page, "reg")
    # C11 made C2's twin: no expression, and why
    page.fill("#reg-overlay", "= C11 isInArea area_red")
    page.click("#reg-run")
    expect(card.locator(".answer.failed")).to_be_visible()
    why = card.locator(".why")
    expect(why).to_contain_text("distractor")
    expect(why.locator("li", has_text="C11")).to_contain_text("believes nothing of C2 that C11 lacks")
    shot(page, "reg-failure")
    # a line the parser cannot read names its line; the server's errors too
    page.fill("#reg-overlay", "+ C8 isInArea")
    page.click("#reg-run")
    expect(page.locator("#reg-status")).to_contain_text("line 1")
    page.fill("#reg-overlay", "\n+ C8 noSuchProperty area_red")
    page.click("#reg-run")
    expect(card.locator(".status.error")).to_contain_text("(line 2)")
    # the graph of the hearer's objects; by keyboard, an object picked as a click picks it
    page.fill("#reg-overlay", "")
    page.check('input[name="reg-view"][value="graph"]')
    expect(page.locator("#reg-graph canvas").first).to_be_attached()
    live = page.locator("#reg-graph + .graph-focus")
    expect(live).to_contain_text("arrow keys")
    page.locator("#reg-graph").focus()
    for _ in range(100):
        page.keyboard.press("ArrowRight")
        if live.text_content().lstrip(":").startswith("C11 ("):
            break
    expect(live).to_contain_text("C11 (")
    page.keyboard.press("Enter")
    expect(page.locator("#reg-target")).to_have_value("C11")
    expect(page.locator("#reg-status")).to_contain_text("C11: 2 answers")


POSES = """@prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
@prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
@prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
@prefix : <http://kbreg.org/onto#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
@prefix owl: <http://www.w3.org/2002/07/owl#> .
:Box rdfs:subClassOf dul:PhysicalObject . :Box rdfs:label "box"@en .
:Table rdfs:subClassOf dul:PhysicalObject . :Table rdfs:label "table"@en .
:red_box a :Box ; :hasColour :red .
:blue_box a :Box ; :hasColour :blue .
:table_1 a :Table .
:wb_table a dul:PhysicalObject .
:red rdfs:label "red"@en . :blue rdfs:label "blue"@en .
:hasColour a owl:ObjectProperty .
"""

QUARTER_TURN = "0 0 0.7071068 0.7071068"


def pose(name, x, y, z=0.8, quaternion="0 0 0 1", frame=None):
    relative = f"; knowrob:relativeTo :{frame}" if frame else ""
    return f"""
:{name} soma:hasLocalization [ a soma:Localization ; soma:hasSpaceRegion [ a soma:6DPose ;
    knowrob:translation "{x} {y} {z}" ; knowrob:quaternion "{quaternion}" {relative} ] ] ;
  soma:hasShape [ a soma:Shape ; dul:hasRegion [ a soma:BoxShape ; soma:hasWidth 0.3 ; soma:hasDepth 0.2 ; soma:hasHeight 0.1 ] ] .
"""


def test_objects_picked_from_above_where_kbreg_places_them(page):
    # the red box is posed in the frame of a table turned a quarter turn at (1, 1): kbreg
    # places it at (1, 1.4) in the world; the agent's own individual is the viewpoint
    doc = (
        POSES
        + pose("table_1", 1.0, 1.0, 0.4, QUARTER_TURN)
        + pose("red_box", 0.4, 0.0, 0.45, frame="table_1")
        + pose("blue_box", 2.1, -0.3)
        + pose("wb_table", 0.0, -1.0, 1.2, QUARTER_TURN)
    )
    try:
        api("Agents/DeleteAgent", {"name": "wb_table"})
    except urllib.error.HTTPError:
        pass
    api("Agents/CreateAgent", {"name": "wb_table", "documents": [{"name": "table.ttl", "content": doc}]})
    try:
        open_page(page, "reg")
        hearers = page.locator("#reg-hearers input")
        for i in range(hearers.count()):
            box = hearers.nth(i)
            box.set_checked(box.get_attribute("value") == "wb_table")
        page.check('input[name="reg-view"][value="top"]')
        boxes = page.locator("#reg-top g.pose")
        expect(boxes).to_have_count(4)
        red = page.locator('#reg-top g.pose[data-entity="red_box"]')
        expect(red).to_have_attribute("aria-label", "red_box, Box at 1, 1.4 (posed on table_1)")
        # the viewer, where its pose is, and the caption saying so
        expect(page.locator("#reg-top .viewer")).to_have_attribute("aria-label", "the viewpoint: wb_table's pose, looking along 0, 1")
        expect(page.locator("#reg-top-caption")).to_contain_text("seen from wb_table's pose")
        blue = page.locator('#reg-top g.pose[data-entity="blue_box"]')
        blue.focus()
        page.keyboard.press("Enter")
        expect(page.locator("#reg-answers .said").first).to_contain_text("blue")
        expect(blue).to_have_class("pose selected")
        shot(page, "reg-top-down")
        # a hypothetical move, typed in: the view shows the planned state, the agent keeps its own
        page.fill("#reg-overlay", "@ blue_box 3 2 0.8")
        page.click("#reg-run")
        expect(blue).to_have_attribute("aria-label", "blue_box, Box at 3, 2")
        expect(page.locator("#reg-top-caption")).to_contain_text("hypothetical change")
        page.fill("#reg-overlay", "@ blue_box 3")
        page.click("#reg-run")
        expect(page.locator("#reg-status")).to_contain_text("line 1: @ needs an object, then x y z")
        space = json.loads(
            urllib.request.urlopen(
                urllib.request.Request(
                    f"{BASE}/api/space",
                    data=json.dumps({"agent": "wb_table"}).encode(),
                    headers={"Content-Type": "application/json"},
                ),
                timeout=30,
            ).read()
        )
        at = {p["entity"]: p["position"][:2] for p in space["placements"]}
        assert at["blue_box"] == [2.1, -0.3], at
        # perception moves the box (a write through the API): the view follows, no reload
        page.fill("#reg-overlay", "")
        page.click("#reg-run")
        expect(blue).to_have_attribute("aria-label", "blue_box, Box at 2.1, -0.3")
        place = {"place": {"subject": "blue_box", "translation": [0.5, 2.5, 0.8]}}
        api("Facts/Update", {"agent": "wb_table", "changes": [place]})
        expect(blue).to_have_attribute("aria-label", "blue_box, Box at 0.5, 2.5", timeout=5000)
        expect(page.locator("#reg-top-caption")).to_contain_text("version 2")
    finally:
        api("Agents/DeleteAgent", {"name": "wb_table"})


def test_agents_made_from_files_forked_and_deleted_in_the_page(page, tmp_path):
    scene = tmp_path / "boxes.ttl"
    scene.write_text(POSES + pose("red_box", 0.2, 0.5) + pose("blue_box", 1.1, -0.3))
    more = tmp_path / "more.ttl"
    more.write_text(POSES + ":green_box a :Box ; :hasColour :green .\n:green rdfs:label \"green\"@en .\n" + pose("green_box", 0.6, 1.2))
    for name in ("wb_files", "wb_files_copy"):
        try:
            api("Agents/DeleteAgent", {"name": name})
        except urllib.error.HTTPError:
            pass
    page.on("dialog", lambda d: d.accept())
    try:
        open_page(page, "agents")
        page.fill("#create-name", "wb_files")
        page.set_input_files("#create-files", str(scene))
        page.click("#create-run")
        expect(page.locator("#agents-status")).to_contain_text("wb_files created")
        expect(page.locator("#agents-detail")).to_contain_text("statements read from boxes.ttl")
        row = page.locator("#agents-table tbody tr", has=page.locator("th", has_text="wb_files"))
        expect(row.first).to_contain_text("core")
        # the same name again: the server's refusal, said
        page.fill("#create-name", "wb_files")
        page.click("#create-run")
        expect(page.locator("#agents-status")).to_have_class("status error")
        expect(page.locator("#agents-status")).to_contain_text("wb_files")
        # more files into it, another profile, a copy
        page.select_option("#load-agent", "wb_files")
        page.set_input_files("#load-files", str(more))
        page.click("#load-run")
        expect(page.locator("#agents-status")).to_contain_text("loaded into wb_files: now version 2")
        page.select_option("#profile-agent", "wb_files")
        page.select_option("#profile-name", "owl-rl")
        page.click("#profile-run")
        expect(page.locator("#agents-status")).to_contain_text("wb_files reasons by owl-rl now")
        expect(page.locator("#agents-table tbody tr", has=page.locator("th", has_text="wb_files")).first).to_contain_text("owl-rl")
        page.fill("#create-name", "wb_files_copy")
        page.select_option("#create-fork", "wb_files")
        page.click("#create-run")
        expect(page.locator("#agents-status")).to_contain_text("wb_files_copy created as a copy of wb_files")
        shot(page, "agents")
        # the copy's geometry, from above: all three boxes
        page.locator("#tab-reg").click()
        only_hearers(page, ["wb_files_copy"])
        page.check('input[name="reg-view"][value="top"]')
        expect(page.locator("#reg-top g.pose")).to_have_count(3)
        page.locator('#reg-top g.pose[data-entity="green_box"]').click()
        expect(page.locator("#reg-answers .said").first).to_contain_text("green")
        # deleted from the table
        page.locator("#tab-agents").click()
        page.get_by_role("button", name="delete wb_files_copy").click()
        expect(page.locator("#agents-status")).to_contain_text("wb_files_copy deleted")
        expect(page.locator("#agents li", has_text="wb_files_copy")).to_have_count(0, timeout=5000)
    finally:
        for name in ("wb_files", "wb_files_copy"):
            try:
                api("Agents/DeleteAgent", {"name": name})
            except urllib.error.HTTPError:
                pass


def only_hearers(page, names):
    hearers = page.locator("#reg-hearers input")
    for i in range(hearers.count()):
        box = hearers.nth(i)
        box.set_checked(box.get_attribute("value") in names)


def test_the_options_of_the_search_change_what_the_robot_says(page):
    open_page(page, "reg")
    only_hearers(page, ["human_0"])
    page.locator("#reg-objects button", has_text="C2").first.click()
    card = page.locator("#reg-answers article", has_text="to human_0")
    expect(card.locator(".said").first).to_contain_text("the red cube in the red area")
    # a colour-blind hearer: no colour (the options open from the keyboard, every field named)
    page.locator("#reg-options summary").focus()
    page.keyboard.press("Enter")
    expect(page.locator("#reg-unusable")).to_be_visible()
    assert unnamed(page) == []
    page.fill("#reg-unusable", "hasColor")
    page.click("#reg-run")
    said = card.locator(".said").first
    expect(said).to_contain_text("digit")
    expect(said).not_to_contain_text("red cube")
    expect(page.locator("#reg-status")).to_contain_text("not hasColor")
    # only colours: C2 cannot be told from the other red cubes, and the options say why
    page.fill("#reg-unusable", "")
    page.fill("#reg-usable", "hasColor")
    page.click("#reg-run")
    expect(card.locator(".answer.failed")).to_be_visible()
    expect(card.locator(".why li", has_text="C8")).to_contain_text("the options bar those properties")
    # costs: the colour made dear, the digit cheap
    page.fill("#reg-usable", "")
    page.fill("#reg-costs", "hasColor=5, hasDigit=0.1")
    page.click("#reg-run")
    expect(card.locator(".said").first).to_contain_text("digit")
    expect(card.locator(".said").first).not_to_contain_text("red cube")
    shot(page, "reg-options")
    # what people would say, and a budget; a cost that is not a number is refused by name
    page.fill("#reg-costs", "")
    page.select_option("#reg-style", "REG_STYLE_HUMAN")
    page.click("#reg-run")
    expect(page.locator("#reg-status")).to_contain_text("style human")
    expect(card.locator(".answer.ok")).to_be_visible()
    page.fill("#reg-costs", "hasColor=cheap")
    page.click("#reg-run")
    expect(page.locator("#reg-status")).to_contain_text("options, property costs: `hasColor=cheap`")
    # an unknown property: the server's message, in the card
    page.fill("#reg-costs", "")
    page.fill("#reg-unusable", "hasColour")
    page.click("#reg-run")
    expect(card.locator(".status.error")).to_contain_text("hasColour")


def test_several_states_are_answered_as_a_stream(page):
    open_page(page, "reg")
    only_hearers(page, ["robot", "human_0"])
    page.fill("#reg-overlay", "# as believed\n---\n= C8 isInArea area_red\n---\n= C11 isInArea area_red")
    page.locator("#reg-objects button", has_text="C2").first.click()
    card = page.locator("#reg-answers article", has_text="to human_0")
    rows = card.locator("table.states tbody tr")
    expect(rows).to_have_count(3)
    expect(rows.nth(0).locator(".said")).to_contain_text("the red cube in the red area")
    expect(rows.nth(1).locator(".said")).to_contain_text("the cube with the digit 1 in the red area")
    expect(rows.nth(2).locator(".said")).to_contain_text("no expression: 1 distractor left (C11)")
    expect(card).to_contain_text("3 states answered in order")
    expect(page.locator("#reg-status")).to_contain_text("in 3 hypothetical states")
    shot(page, "reg-states")
    # a bad change in the second state: the stream ends there, naming the state and the line
    page.fill("#reg-overlay", "---\n+ C8 noSuchProperty area_red")
    page.click("#reg-run")
    expect(card.locator(".status.error")).to_contain_text("state 2:")
    expect(card.locator(".status.error")).to_contain_text("(line 2)")


def test_interpret_and_answer_the_question(page):
    open_page(page, "interpret")
    page.select_option("#interpret-speaker", "human_0")
    page.fill("#interpret-text", "the cube")
    page.press("#interpret-text", "Enter")
    log = page.locator("#dialogue")
    expect(log.locator(".question")).to_contain_text("Do you mean")
    expect(page.locator("#reply-form")).to_be_visible()
    expect(page.locator("#reply-text")).to_be_focused()
    page.fill("#reply-text", "the green one")
    page.press("#reply-text", "Enter")
    expect(log.locator(".resolved")).to_contain_text("I understand: C1")
    shot(page, "interpret")
    # pointing at a candidate
    page.fill("#interpret-text", "the red cube with the digit 1")
    page.click("#interpret-run")
    expect(log.locator(".question")).to_contain_text("Do you mean")
    page.locator("#reply-point button", has_text="C11").click()
    expect(log.locator(".resolved")).to_contain_text("I understand: C11")


def test_changes_made_by_others_appear_without_reload(page, agents):
    plan = agents("wb_live", "robot")
    open_page(page)
    page.select_option("#sparql-target", plan)
    page.locator("#sparql-editor .cm-content").click()
    page.keyboard.press("Control+a")
    page.keyboard.type("SELECT ?area WHERE { :C8 :isInArea ?area }")
    page.click("#sparql-run")
    expect(page.locator("#sparql-results td")).to_have_text(":area_black")
    chip = page.locator("#agents li", has_text=plan)
    expect(chip).to_contain_text("v1")
    replace(plan, "C8", "isInArea", "area_red")  # a planner's write, through the API
    expect(page.locator("#sparql-results td")).to_have_text(":area_red", timeout=5000)
    expect(chip).to_contain_text("v2")
    expect(page.locator("#sparql-status")).to_contain_text("version 2")
    # a new agent appears in the lists
    fork("wb_new", "robot")
    try:
        expect(page.locator("#sparql-target option[value=wb_new]")).to_be_attached(timeout=5000)
    finally:
        api("Agents/DeleteAgent", {"name": "wb_new"})
    expect(page.locator("#sparql-target option[value=wb_new]")).not_to_be_attached(timeout=5000)


NAMED = """
const named = (el) => {
  if (el.getAttribute("aria-label") || el.getAttribute("aria-labelledby")) return true;
  if (el.labels && el.labels.length) return true;
  if (el.closest("label")) return true;
  return (el.textContent || "").trim().length > 0;
};
const controls = [...document.querySelectorAll("input, select, textarea, button, [role=button], [role=tab], [contenteditable=true]")];
return controls.filter((el) => el.offsetParent !== null || el.closest("svg")).filter((el) => !named(el)).map((el) => el.outerHTML.slice(0, 120));
"""


def unnamed(page):
    return page.evaluate(f"() => {{ {NAMED} }}")


def test_accessibility_basics(page):
    open_page(page)
    assert page.evaluate("document.documentElement.lang") == "en"
    assert page.title() == "kbreg workbench"
    expect(page.locator("h1")).to_have_count(1)
    # the tabs by keyboard: arrows move between them, each panel has named controls
    page.locator("#tab-sparql").focus()
    for tab in ["diff", "reg", "interpret", "agents"]:
        page.keyboard.press("ArrowRight")
        expect(page.locator(f"#tab-{tab}")).to_be_focused()
        expect(page.locator(f"#tab-{tab}")).to_have_attribute("aria-selected", "true")
        expect(page.locator(f"#panel-{tab}")).to_be_visible()
        page.wait_for_timeout(300)
        assert unnamed(page) == [], (tab, unnamed(page))
    page.keyboard.press("ArrowRight")
    expect(page.locator("#tab-sparql")).to_be_focused()
    assert unnamed(page) == []
    # Tab leaves the tab list for the panel's controls; the editor lets Tab go on
    page.keyboard.press("Tab")
    expect(page.locator("#sparql-target")).to_be_focused()
    page.locator("#sparql-editor .cm-content").focus()
    page.keyboard.press("Tab")
    focused = page.evaluate("document.activeElement.className")
    assert "cm-content" not in focused, focused
    # the REG list by keyboard: Tab to an object, Enter picks it
    page.locator("#tab-reg").click()
    first = page.locator("#reg-objects button").first
    first.focus()
    page.keyboard.press("Enter")
    expect(page.locator("#reg-answers article").first).to_be_visible()
    assert unnamed(page) == []
    # live regions announce results
    for region in ["#sparql-status", "#diff-status", "#reg-status", "#dialogue", "#agents-status"]:
        assert page.get_attribute(region, "aria-live") == "polite", region


def test_a_server_with_tokens_asks_for_one(browser):
    binary = os.environ.get("KBREG_BIN")
    if not binary:
        pytest.skip("KBREG_BIN names no kbreg binary")
    token = "workbench-0123456789abcdef"
    with tempfile.TemporaryDirectory() as d:
        tokens = Path(d) / "tokens"
        tokens.write_text(f"viewer read * {token}\n")
        tokens.chmod(0o600)
        server = subprocess.Popen(
            [binary, "serve", "--in-memory", "--addr", "127.0.0.1:0", "--http", "127.0.0.1:0", "--tokens", str(tokens)],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        try:
            server.stdout.readline()
            http = server.stdout.readline().strip().removeprefix("kbreg http on ")
            context = browser.new_context(viewport={"width": 1400, "height": 950})
            page = context.new_page()
            page.goto(f"http://{http}/")
            dialog = page.locator("#token-dialog")
            expect(dialog).to_be_visible()
            page.fill("#token-input", token)
            page.press("#token-input", "Enter")
            expect(page.locator("#live")).to_have_class("live up", timeout=10_000)
            expect(page.locator("#agents li")).to_have_count(2)
            page.click("#sparql-run")
            expect(page.locator("#sparql-status")).to_contain_text("rows on agent robot")
            context.close()
        finally:
            server.terminate()
            server.wait(timeout=10)
