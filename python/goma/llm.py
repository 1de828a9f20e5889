"""Natural language around goma's symbolic messages: translators and an LLM chat adapter.

GOMA plans on symbolic messages (Overcooked: ``share_info <item>_<stage>``, ``ask_info <item>``).
A *translator* turns them into text for people and text back into symbolic messages. Any object
with the two methods of :class:`Translator` will do — a deterministic
:class:`TemplateTranslator` is the default, :class:`OpenAIChatTranslator` asks an
OpenAI-compatible chat model (``pip install goma[openai]``). :class:`Translated` puts one
around an agent that speaks symbolically (``goma.OvercookedAssistant`` or
``goma.OvercookedHuman``), so it hears and says text.

A translator that raises, returns something other than text, or text that does not parse raises
:class:`goma.CallbackError` naming the callback; the agent is left as it was (when the outgoing
translation fails, the step's action and symbolic messages ride on the error as ``.action`` and
``.messages``), so the next step works.
"""

from __future__ import annotations

import re
from typing import Any, Callable, Dict, List, Mapping, Optional, Protocol, Sequence, Tuple, runtime_checkable

from . import _goma

__all__ = [
    "CallbackError",
    "HouseholdTemplateTranslator",
    "MessageLikelihood",
    "OpenAIChatTranslator",
    "TemplateTranslator",
    "Translated",
    "Translator",
]

Context = Mapping[str, Any]


class CallbackError(_goma.GomaError):
    """A user callback (translator, likelihood) raised or returned something unusable."""

    def __init__(self, callback: str, message: str, *, action: Optional[int] = None,
                 messages: Optional[List[str]] = None) -> None:
        super().__init__(f"{callback}: {message}")
        self.callback = callback
        self.action = action
        self.messages = messages


@runtime_checkable
class Translator(Protocol):
    """Symbolic messages to text and back."""

    def to_text(self, message: str, context: Context) -> str:
        """The text of one symbolic message (``context``: domain, speaker, items, stages)."""
        ...

    def from_text(self, text: str, context: Context) -> List[str]:
        """The symbolic messages a text says (none when it says nothing goma understands)."""
        ...


class MessageLikelihood(Protocol):
    """``P(u | g)`` of the human's request under each goal hypothesis, for goal inference: pass
    one as ``goma.HouseholdAssistant(..., message_likelihood=...)``. ``goals`` are the hypotheses,
    each a list of predicates such as ``"on_plate_kitchentable(231): 2"``; return one weight per
    goal (any scale), or None to keep goma's built-in likelihood."""

    def __call__(self, message: str, goals: List[List[str]]) -> Optional[List[float]]:
        ...


STAGE_WORDS = {
    "fresh": "is still fresh (not started)",
    "held": "is in hand, about to go on",
    "cooking": "is cooking",
    "ready": "is ready",
    "assembled": "is on the plate",
}


class TemplateTranslator:
    """Fixed English sentences, parsed back exactly: ``share_info potato_cooking`` ⇄
    "My potato is cooking.", ``ask_info tomato`` ⇄ "How far is your tomato?"."""

    def to_text(self, message: str, context: Context) -> str:
        """The template sentence of one symbolic message; a ``ValueError`` for one it does not
        know."""
        kind, _, arg = message.partition(" ")
        if kind == "share_info":
            item, _, stage = arg.rpartition("_")
            if stage in STAGE_WORDS and item:
                return f"My {item} {STAGE_WORDS[stage]}."
        if kind == "ask_info" and arg:
            return f"How far is your {arg}?"
        raise ValueError(f"not a symbolic message: {message!r}")

    def from_text(self, text: str, context: Context) -> List[str]:
        """The symbolic messages of the template sentences in ``text`` (none for other text)."""
        out: List[str] = []
        for sentence in re.split(r"(?<=[.?!])\s+", text.strip()):
            m = re.fullmatch(r"How far is your (\S+)\?", sentence)
            if m:
                out.append(f"ask_info {m.group(1)}")
                continue
            for stage, words in STAGE_WORDS.items():
                m = re.fullmatch(rf"My (\S+) {re.escape(words)}\.", sentence)
                if m:
                    out.append(f"share_info {m.group(1)}_{stage}")
                    break
        return out


class HouseholdTemplateTranslator:
    """Fixed English sentences for the household's messages, parsed back exactly, naming objects
    by class and id as VirtualHome does: ``share_info inside_plate_459_306`` ⇄ "plate(459) is
    inside fridge(306).", ``ask_info plate_459`` ⇄ "Where is plate(459)?", ``request_help
    on_plate_231:2`` ⇄ "Help me with putting 2 plate on kitchentable(231).", ``dont_know
    plate_459`` ⇄ "Sorry, I don't know where plate(459) is." ``classes`` maps node ids to class
    names (``goma.HouseholdWorld.node_classes``)."""

    def __init__(self, classes: Mapping[int, str]) -> None:
        self.classes = dict(classes)

    def _place(self, node: str) -> str:
        return f"{self.classes.get(int(node), 'node')}({node})"

    def to_text(self, message: str, context: Context) -> str:
        """The template sentence of one household message, objects as ``class(id)``; a
        ``ValueError`` for one it does not know."""
        kind, _, arg = message.partition(" ")
        if kind == "request_help":
            parts = []
            for pred in arg.split():
                key, _, count = pred.rpartition(":")
                rel, _, rest = key.partition("_")
                cls, _, target = rest.rpartition("_")
                parts.append(f"putting {count} {cls} {rel} {self._place(target)}")
            return "Help me with " + " and ".join(parts) + "."
        if kind in ("ask_info", "dont_know"):
            cls, _, node = arg.rpartition("_")
            return f"Where is {cls}({node})?" if kind == "ask_info" else f"Sorry, I don't know where {cls}({node}) is."
        if kind == "share_info":
            rel, _, rest = arg.partition("_")
            obj, _, place = rest.rpartition("_")
            cls, _, node = obj.rpartition("_")
            return f"{cls}({node}) is {rel} {self._place(place)}."
        raise ValueError(f"not a household message: {message!r}")

    def from_text(self, text: str, context: Context) -> List[str]:
        """The symbolic message of one template sentence (none for other text)."""
        t = text.strip()
        m = re.fullmatch(r"Help me with (.+)\.", t)
        if m:
            preds = []
            for part in m.group(1).split(" and "):
                p = re.fullmatch(r"putting (\d+) (\S+) (on|inside) \S+\((\d+)\)", part)
                if not p:
                    return []
                preds.append(f"{p.group(3)}_{p.group(2)}_{p.group(4)}:{p.group(1)}")
            return ["request_help " + " ".join(preds)]
        m = re.fullmatch(r"Where is (\S+)\((\d+)\)\?", t)
        if m:
            return [f"ask_info {m.group(1)}_{m.group(2)}"]
        m = re.fullmatch(r"Sorry, I don't know where (\S+)\((\d+)\) is\.", t)
        if m:
            return [f"dont_know {m.group(1)}_{m.group(2)}"]
        m = re.fullmatch(r"(\S+)\((\d+)\) is (on|inside) \S+\((\d+)\)\.", t)
        if m:
            return [f"share_info {m.group(3)}_{m.group(1)}_{m.group(2)}_{m.group(4)}"]
        return []


def _call(callback: str, fn: Callable[..., Any], *args: Any) -> Any:
    try:
        return fn(*args)
    except Exception as e:  # a user callback: anything it raises is reported, nothing is lost
        raise CallbackError(callback, f"raised {type(e).__name__}: {e}") from e


class Translated:
    """An agent that hears and says text: ``step(state, heard_texts, *more) -> (action, texts)``.

    ``agent`` is anything with ``step(state, heard: list[str], *more) -> (action, list[str])`` on
    symbolic messages (``goma.OvercookedAssistant`` / ``OvercookedHuman`` on a kitchen,
    ``goma.HouseholdAssistant`` / ``HouseholdHuman`` on a world). ``items`` name what the
    messages may mention (item names, or ``class(id)`` objects) for the translator's prompts.
    """

    def __init__(self, agent: Any, translator: Optional[Translator] = None, speaker: str = "assistant",
                 items: Sequence[str] = (), domain: str = "overcooked") -> None:
        self.agent = agent
        self.translator: Translator = translator if translator is not None else TemplateTranslator()
        self.context: Dict[str, Any] = {"domain": domain, "speaker": speaker, "items": list(items),
                                        "stages": list(STAGE_WORDS) if domain == "overcooked" else []}

    def hear(self, texts: Sequence[str]) -> List[str]:
        """The symbolic messages of ``texts`` (validated by the next :meth:`step`)."""
        out: List[str] = []
        for text in texts:
            parsed = _call("translator.from_text", self.translator.from_text, text, self.context)
            if not isinstance(parsed, list) or not all(isinstance(m, str) for m in parsed):
                raise CallbackError("translator.from_text",
                                    f"returned {type(parsed).__name__}, expected a list of str, for {text!r}")
            out.extend(parsed)
        return out

    def step(self, state: Any, heard: Sequence[str] = (), *more: Any) -> Tuple[int, List[str]]:
        """The agent's step on ``state`` having heard the texts ``heard``: its action and what it
        says, as text; a ``CallbackError`` names the translator's call that failed."""
        symbolic = self.hear(heard)
        try:
            action, says = self.agent.step(state, symbolic, *more)
        except _goma.MessageError as e:
            raise CallbackError("translator.from_text", f"gave a message goma does not understand: {e}") from e
        texts: List[str] = []
        for message in says:
            try:
                text = _call("translator.to_text", self.translator.to_text, message, self.context)
            except CallbackError as e:
                e.action, e.messages = action, list(says)
                raise
            if not isinstance(text, str):
                raise CallbackError("translator.to_text", f"returned {type(text).__name__}, expected str",
                                    action=action, messages=list(says))
            texts.append(text)
        return action, texts


class OpenAIChatTranslator:
    """A translator that asks an OpenAI-compatible chat model (``pip install goma[openai]``).

    Few-shot prompts per domain ground the messages in the scenario's names — Overcooked item
    names, household objects as ``class(id)`` (``Translated(..., items=...)``) — and the model's
    answer to ``from_text`` must be symbolic messages, one a line (or ``none``), checked by goma.
    With ``goma.HouseholdAssistant(world, "coela")`` this runs CoELA's messages through a real LLM.
    """

    SYSTEM = {
        "overcooked": (
            "You translate between a cooking assistant's symbolic messages and short English sentences. "
            "Symbolic messages are `share_info <item>_<stage>` (stages: fresh, held, cooking, ready, "
            "assembled) and `ask_info <item>`. Use only these item names: {items}."
        ),
        "household": (
            "You translate between a household assistant's symbolic messages and short English sentences. "
            "Objects are named <class>_<id> in symbolic messages and <class>(<id>) in English; keep every id. "
            "Symbolic messages are `request_help <on|inside>_<class>_<target id>:<count> ...`, "
            "`ask_info <class>_<id>`, `share_info <on|inside>_<class>_<id>_<place id>` and "
            "`dont_know <class>_<id>`. Objects you may name: {items}."
        ),
    }
    TO_TEXT = {
        "overcooked": [("share_info potato_cooking", "My potato is cooking."),
                       ("ask_info tomato", "How far is your tomato?")],
        "household": [("share_info inside_plate_459_306", "plate(459) is inside fridge(306)."),
                      ("ask_info wineglass_12", "Where is wineglass(12)?")],
    }
    FROM_TEXT = {
        "overcooked": [("My patty is on the stove now.", "share_info patty_cooking"), ("Nothing to report.", "none")],
        "household": [("The plate 459 is in the fridge 306.", "share_info inside_plate_459_306"),
                      ("Nothing to report.", "none")],
    }

    def __init__(self, base_url: str, model: str, api_key: str = "none", timeout: float = 30.0,
                 client: Any = None) -> None:
        if client is None:
            try:
                import openai  # imported lazily: an optional extra
            except ImportError as e:  # pragma: no cover - depends on the install
                raise _goma.GomaError("OpenAIChatTranslator needs the openai package: pip install goma[openai]") from e
            client = openai.OpenAI(base_url=base_url, api_key=api_key, timeout=timeout, max_retries=0)
        self.client = client
        self.model = model

    def _ask(self, context: Context, shots: Dict[str, List[Tuple[str, str]]], text: str) -> str:
        domain = "household" if context.get("domain") == "household" else "overcooked"
        items = ", ".join(context.get("items", [])) or "the scenario's objects"
        messages: List[Dict[str, str]] = [{"role": "system", "content": self.SYSTEM[domain].format(items=items)}]
        for q, a in shots[domain]:
            messages += [{"role": "user", "content": q}, {"role": "assistant", "content": a}]
        messages.append({"role": "user", "content": text})
        reply = self.client.chat.completions.create(model=self.model, messages=messages, temperature=0)
        content = reply.choices[0].message.content
        if not isinstance(content, str):
            raise ValueError("the model returned no text")
        return content.strip()

    def to_text(self, message: str, context: Context) -> str:
        """The model's sentence for one symbolic message."""
        return self._ask(context, self.TO_TEXT, message)

    def from_text(self, text: str, context: Context) -> List[str]:
        """The model's symbolic messages for ``text``, one a line of its answer (``none``: none)."""
        answer = self._ask(context, self.FROM_TEXT, text)
        lines = [line.strip().strip("`") for line in answer.splitlines() if line.strip()]
        return [line for line in lines if line.lower() != "none"]
