"""Run one Overcooked episode with GOMA's assistant and goma's simulated human talking through
a custom translator, printing every message as it is said.

    python python/examples/translated_episode.py [recipe] [run]
"""

from __future__ import annotations

import sys
from typing import Any, List, Mapping

import goma
from goma.llm import TemplateTranslator, Translated


class Chatty(TemplateTranslator):
    """The template sentences, each one printed (with its symbolic form) as it is said."""

    def __init__(self, clock: goma.OvercookedKitchen) -> None:
        self.clock = clock

    def to_text(self, message: str, context: Mapping[str, Any]) -> str:
        text = super().to_text(message, context)
        print(f"step {self.clock.step_count:3d}  {context['speaker']:>9}: {text}   [{message}]")
        return text


def main(recipe: str = "ramen", run: int = 0) -> dict[str, Any]:
    kitchen = goma.OvercookedKitchen(recipe)
    human = Translated(goma.OvercookedHuman(kitchen, 0, run=run), Chatty(kitchen), speaker="human")
    assistant = Translated(goma.OvercookedAssistant(kitchen, "goma", run=run), Chatty(kitchen), speaker="assistant")
    to_human: List[str] = []
    to_assistant: List[str] = []
    utterances = 0
    while not kitchen.is_done:
        h, human_says = human.step(kitchen, to_human)
        a, assistant_says = assistant.step(kitchen, to_assistant)
        kitchen.step([h, a])
        utterances += len(assistant_says)
        to_human, to_assistant = assistant_says, human_says
    result = {"steps": kitchen.step_count, "utterances": utterances, "coldness": kitchen.coldness,
              "delivered": kitchen.all_delivered}
    print(f"{recipe}: {result}")
    return result


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "ramen", int(sys.argv[2]) if len(sys.argv) > 2 else 0)
