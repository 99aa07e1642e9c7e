#!/usr/bin/python3
"""Fills unfinished messages of a Qt .ts file with the translation the same source text has
elsewhere, in the file before an update (`OLD`) or in another context of the file itself.
Code that moves from one class to another changes its messages' context (lupdate then marks
them unfinished); the German text is the same. Plural forms are carried whole.

    scripts/carry_translations.py translations/tofworkbench_de.ts OLD.ts
"""
import sys
import xml.etree.ElementTree as ET


def translations(root):
    known = {}
    for m in root.iter("message"):
        src = m.findtext("source")
        t = m.find("translation")
        if src is None or t is None or t.get("type") in ("unfinished", "obsolete", "vanished"):
            continue
        known.setdefault(src, t)
    return known


def main():
    path, old = sys.argv[1], sys.argv[2]
    tree = ET.parse(path)
    known = translations(ET.parse(old).getroot())
    known.update(translations(tree.getroot()))
    filled = missing = 0
    for m in tree.getroot().iter("message"):
        t = m.find("translation")
        if t is None or t.get("type") != "unfinished":
            continue
        src = m.findtext("source")
        if src in known:
            done = known[src]
            t.attrib.pop("type")
            t.text = done.text
            for child in list(t):
                t.remove(child)
            for child in done:
                t.append(child)
            filled += 1
        else:
            missing += 1
            print("no translation yet:", src, file=sys.stderr)
    tree.write(path, encoding="utf-8", xml_declaration=True)
    print(f"filled {filled}, still unfinished {missing}")


if __name__ == "__main__":
    main()
