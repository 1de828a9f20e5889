"""Translators between goma's symbolic messages and text, callbacks that fail, and the OpenAI
chat adapter against a small local server that speaks the chat-completions protocol."""

from __future__ import annotations

import json
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, Callable, Iterator, List, Optional

import pytest

import goma
from goma.llm import CallbackError, OpenAIChatTranslator, TemplateTranslator, Translated

ITEMS = ["tomato", "lettuce", "patty", "potato"]
STAGES = ["fresh", "held", "cooking", "ready", "assembled"]
CONTEXT = {"domain": "overcooked", "speaker": "assistant", "items": ITEMS, "stages": STAGES}


def test_the_template_translator_round_trips_every_message() -> None:
    t = TemplateTranslator()
    messages = [f"share_info {i}_{s}" for i in ITEMS for s in STAGES] + [f"ask_info {i}" for i in ITEMS]
    for m in messages:
        text = t.to_text(m, CONTEXT)
        assert text and "_" not in text, text
        assert t.from_text(text, CONTEXT) == [m]
    both = t.to_text(messages[0], CONTEXT) + " " + t.to_text(messages[-1], CONTEXT)
    assert t.from_text(both, CONTEXT) == [messages[0], messages[-1]]
    assert t.from_text("Lovely weather.", CONTEXT) == []


def test_agents_talking_through_templates_play_the_same_episode() -> None:
    kitchen = goma.OvercookedKitchen("steak_fries")
    human = Translated(goma.OvercookedHuman(kitchen, 0, run=1), speaker="human")
    assistant = Translated(goma.OvercookedAssistant(kitchen, "heur-comm", run=1))
    to_human: List[str] = []
    to_assistant: List[str] = []
    said = 0
    while not kitchen.is_done:
        h, human_says = human.step(kitchen, to_human)
        a, assistant_says = assistant.step(kitchen, to_assistant)
        kitchen.step([h, a])
        said += len(assistant_says)
        assert all(" " in t and "_" not in t for t in assistant_says + human_says)
        to_human, to_assistant = assistant_says, human_says
    record = goma.run_episode("overcooked", "heur-comm", scenario="steak_fries", run=1)
    assert (kitchen.step_count, said, kitchen.coldness) == (record["steps"], record["utterances"], record["coldness"])


class Raises:
    def to_text(self, message: str, context: Any) -> str:
        raise RuntimeError("model offline")

    def from_text(self, text: str, context: Any) -> List[str]:
        raise RuntimeError("model offline")


class Garbage(TemplateTranslator):
    def __init__(self, out: Any = 42, parsed: Any = None) -> None:
        self.out, self.parsed = out, parsed

    def to_text(self, message: str, context: Any) -> Any:
        return self.out

    def from_text(self, text: str, context: Any) -> Any:
        return self.parsed if self.parsed is not None else super().from_text(text, context)


def test_failing_callbacks_are_named_and_the_next_step_works() -> None:
    kitchen = goma.OvercookedKitchen("burger")
    agent = goma.OvercookedAssistant(kitchen, "heur-comm")
    raising = Translated(agent, Raises())
    with pytest.raises(CallbackError, match=r"translator\.from_text: raised RuntimeError: model offline"):
        raising.step(kitchen, ["My patty is cooking."])
    assert issubclass(CallbackError, goma.GomaError)
    # heur-comm speaks at its first completed sub-goal: step until it does, through a translator
    # that raises on the way out; the action and the symbolic messages ride on the error.
    caught = None
    for _ in range(30):
        try:
            a, _ = raising.step(kitchen, [])
        except CallbackError as e:
            caught = e
            break
        kitchen.step([4, a])
    assert caught is not None and caught.callback == "translator.to_text"
    assert caught.action is not None and caught.messages and caught.messages[0].startswith("share_info")
    kitchen.step([4, caught.action])
    # Garbage out, garbage in, unparsable in: each named; then a good translator goes on.
    with pytest.raises(CallbackError, match="returned list, expected a list of str|returned int, expected a list"):
        Translated(agent, Garbage(parsed=7)).step(kitchen, ["hello"])
    with pytest.raises(CallbackError, match="does not understand: message `share_info soup_hot`"):
        Translated(agent, Garbage(parsed=["share_info soup_hot"])).step(kitchen, ["hello"])
    action, texts = Translated(agent).step(kitchen, ["How far is your potato?"])
    assert 0 <= action < 5 and all(isinstance(t, str) for t in texts)


class ChatServer:
    """A local server answering POST /v1/chat/completions from a list of canned replies (an int
    is an HTTP error status), or, with `answer`, with `answer(the last message's content)`."""

    def __init__(self, replies: List[Any], answer: Optional[Callable[[str], Any]] = None) -> None:
        self.replies = list(replies)
        self.requests: List[dict[str, Any]] = []
        outer = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:  # noqa: N802 - the http.server API
                body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
                outer.requests.append({"path": self.path, "body": body, "auth": self.headers.get("Authorization")})
                reply = answer(body["messages"][-1]["content"]) if answer else outer.replies.pop(0)
                if isinstance(reply, int):
                    self.send_response(reply)
                    self.end_headers()
                    return
                doc = {
                    "id": "chatcmpl-1",
                    "object": "chat.completion",
                    "created": 0,
                    "model": body["model"],
                    "choices": [{"index": 0, "message": {"role": "assistant", "content": reply}, "finish_reason": "stop"}],
                    "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
                }
                data = json.dumps(doc).encode()
                self.send_response(200)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, *args: Any) -> None:
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}/v1"

    def close(self) -> None:
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def chat() -> Iterator[ChatServer]:
    server = ChatServer(["My potato is cooking.", "share_info patty_cooking", "none", 500,
                         "share_info inside_plate_459_306"])
    yield server
    server.close()


def test_the_openai_adapter_speaks_the_chat_protocol(chat: ChatServer) -> None:
    t = OpenAIChatTranslator(chat.url, "local-model", api_key="secret")
    assert t.to_text("share_info potato_cooking", CONTEXT) == "My potato is cooking."
    assert t.from_text("I just put the patty on.", CONTEXT) == ["share_info patty_cooking"]
    assert t.from_text("Nothing new.", CONTEXT) == []
    first = chat.requests[0]
    assert first["path"] == "/v1/chat/completions" and first["auth"] == "Bearer secret"
    body = first["body"]
    assert body["model"] == "local-model"
    assert body["messages"][0]["role"] == "system" and "patty" in body["messages"][0]["content"]
    assert body["messages"][-1] == {"role": "user", "content": "share_info potato_cooking"}
    assert len(body["messages"]) == 2 + 2 * len(OpenAIChatTranslator.TO_TEXT["overcooked"])
    # A server error surfaces as a goma error naming the callback.
    kitchen = goma.OvercookedKitchen("burger")
    agent = Translated(goma.OvercookedAssistant(kitchen, "no-comm"), t)
    with pytest.raises(CallbackError, match=r"translator\.from_text: raised"):
        agent.step(kitchen, ["Hello?"])
    # The household prompt names objects by class and id.
    household = {"domain": "household", "items": ["plate(459)", "fridge(306)"]}
    assert t.from_text("The plate is in the fridge.", household) == ["share_info inside_plate_459_306"]
    system = chat.requests[-1]["body"]["messages"][0]["content"]
    assert "household" in system and "plate(459)" in system and "<class>(<id>)" in system


def test_the_example_prints_each_message_and_plays_the_batch_episode() -> None:
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "python" / "examples" / "translated_episode.py"
    out = subprocess.run([sys.executable, str(script), "steak_fries", "0"], capture_output=True, text=True, check=True)
    lines = out.stdout.strip().splitlines()
    said = [line for line in lines if line.startswith("step")]
    record = goma.run_episode("overcooked", "goma", scenario="steak_fries", run=0)
    assert said, "nobody spoke"
    assert sum(" assistant: " in line for line in said) == record["utterances"]
    assert all("[share_info " in line or "[ask_info " in line for line in said)
    assert lines[-1].startswith("steak_fries: ") and f"'steps': {record['steps']}" in lines[-1]


def first_request(world: goma.HouseholdWorld) -> tuple[int, list[str]]:
    human = goma.HouseholdHuman(world, asks_for_help=True)
    h, said = human.step(world, [])
    world.step([h, 0])
    return h, said


def test_a_message_likelihood_hook_replaces_p_u_given_g() -> None:
    world = goma.HouseholdWorld()
    _, request = first_request(world)
    seen: dict[str, Any] = {}

    def likes_the_largest(message: str, goals: List[List[str]]) -> List[float]:
        seen["message"], seen["goals"] = message, goals
        most = max(len(g) for g in goals)
        return [1.0 if len(g) == most else 0.0 for g in goals]

    hooked = goma.HouseholdAssistant(world, "goma", message_likelihood=likes_the_largest)
    hooked.step(world, request, 0)
    assert seen["message"] == request[0] and len(seen["goals"]) > 1
    top = hooked.mind()["goal_posterior"][0]
    assert len(top["goal"]) == max(len(g) for g in seen["goals"])
    # None keeps the built-in likelihood: the same posterior as no hook at all.
    world2 = goma.HouseholdWorld()
    first_request(world2)
    plain = goma.HouseholdAssistant(world2, "goma")
    plain.step(world2, request, 0)
    world3 = goma.HouseholdWorld()
    first_request(world3)
    none = goma.HouseholdAssistant(world3, "goma", message_likelihood=lambda m, g: None)
    none.step(world3, request, 0)
    assert plain.mind()["goal_posterior"] == none.mind()["goal_posterior"] != hooked.mind()["goal_posterior"]


@pytest.mark.parametrize(
    "hook, pattern",
    [
        (lambda m, g: 1 / 0, r"message_likelihood: raised ZeroDivisionError"),
        (lambda m, g: [1.0], r"message_likelihood: returned 1 weights for \d+ goals"),
        (lambda m, g: "high", r"message_likelihood: returned str, expected a list of numbers"),
        (lambda m, g: [-1.0] * len(g), r"message_likelihood: returned -1: weights must be finite"),
    ],
)
def test_a_failing_likelihood_hook_is_named_and_the_assistant_goes_on(hook: Any, pattern: str) -> None:
    world = goma.HouseholdWorld()
    _, request = first_request(world)
    assistant = goma.HouseholdAssistant(world, "goma", message_likelihood=hook)
    with pytest.raises(CallbackError, match=pattern) as caught:
        assistant.step(world, request, 0)
    assert caught.value.action is not None and caught.value.messages is not None
    assert assistant.mind()["request"], "the request was taken in with the built-in likelihood"
    world.step([0, caught.value.action])
    action, _ = assistant.step(world, [], 0)
    assert 0 <= action <= len(world.action_names())


@pytest.mark.parametrize("method", ["coela", "goma"])
def test_household_agents_talking_through_templates_play_the_batch_episode(method: str) -> None:
    from goma.llm import HouseholdTemplateTranslator

    name = goma.builtin_scenarios("household")[1]
    world = goma.HouseholdWorld(name)
    t = HouseholdTemplateTranslator(world.node_classes)
    human = Translated(goma.HouseholdHuman(world, run=2, asks_for_help=True), t, "human", domain="household")
    assistant = Translated(goma.HouseholdAssistant(world, method, run=2), t, domain="household")
    to_human: List[str] = []
    to_assistant: List[str] = []
    said = 0
    texts: List[str] = []
    while not world.is_done:
        h, human_says = human.step(world, to_human)
        a, assistant_says = assistant.step(world, to_assistant, h)
        world.step([h, a])
        said += len(assistant_says)
        texts += human_says + assistant_says
        to_human, to_assistant = assistant_says, human_says
    record = goma.run_episode("household", method, scenario=name, run=2)
    assert (world.step_count, said) == (record["steps"], record["utterances"])
    assert texts and texts[0].startswith("Help me with putting ")
    assert all("_" not in x for x in texts)


def test_the_household_templates_round_trip() -> None:
    from goma.llm import HouseholdTemplateTranslator

    t = HouseholdTemplateTranslator({231: "kitchentable", 306: "fridge", 459: "plate"})
    for m in [
        "request_help on_plate_231:2 inside_cutleryfork_306:1",
        "ask_info plate_459",
        "dont_know plate_459",
        "share_info inside_plate_459_306",
        "share_info on_plate_459_231",
    ]:
        text = t.to_text(m, {})
        assert t.from_text(text, {}) == [m], text
    assert t.to_text("share_info inside_plate_459_306", {}) == "plate(459) is inside fridge(306)."
