"""A legend beside a picture: one row per coloured part, with what it affords, so a picture says
why a prompt went where it went."""

from __future__ import annotations

from pathlib import Path


def add_legend(png: str | Path, rows: list[tuple[tuple, str]], width: int = 420) -> None:
    """Append a column to the right of `png` with a colour swatch and a line of text per row."""
    from PIL import Image, ImageDraw, ImageFont

    if not rows:
        return
    picture = Image.open(png).convert("RGB")
    font = ImageFont.load_default(size=14)
    line = 20
    height = max(picture.height, 12 + line * len(rows))
    out = Image.new("RGB", (picture.width + width, height), (255, 255, 255))
    out.paste(picture, (0, 0))
    draw = ImageDraw.Draw(out)
    x = picture.width + 10
    for i, (rgb, text) in enumerate(rows):
        y = 8 + i * line
        draw.rectangle([x, y + 2, x + 14, y + 14], fill=tuple(int(round(255 * c)) for c in rgb), outline=(0, 0, 0))
        if draw.textlength(text, font=font) > width - 34:
            while text and draw.textlength(text + "...", font=font) > width - 34:
                text = text[:-1]
            text += "..."
        draw.text((x + 22, y), text, fill=(0, 0, 0), font=font)
    out.save(png)


def part_rows(scene, colours: dict) -> list[tuple[tuple, str]]:
    """(colour, 'part (class): action, action, ...') for each found part of `scene` in `colours`."""
    acts: dict[str, list[str]] = {}
    for a in scene.affordances:
        for c in a.contacts:
            acts.setdefault(c.object_part, [])
            name = a.action.split("_" + c.object_part.split(".", 1)[-1])[0].replace("_", " ")
            if name not in acts[c.object_part]:
                acts[c.object_part].append(name)
    rows = []
    for o in scene.objects:
        for part in o.parts:
            if part not in colours or part not in o.classes:
                continue
            rows.append((colours[part], f"{part.split('.', 1)[1]} ({o.classes[part]}): "
                                        + (", ".join(acts.get(part, [])) or "no affordance")))
    return rows
