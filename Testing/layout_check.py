#!/usr/bin/env python3
"""Checks that the tree is what Documentation/Architecture.md says it is.

- every path the page names exists (the example filter's own paths, under Filters/Drift/, are
  the ones a reader would create);
- no core file (under a Core/ folder) includes VTK, ITK, GDCM or DCMTK headers;
- every Core/CMakeLists.txt builds its core with angiofusion_add_core;
- every VTK module of Filters/, Readers/ and Representations/ is part of the plugin;
- the field-data names of Filters/Common/Core/afFieldNames.h are passed nowhere else as a string to
  a field-data or table accessor in the plugin's C++ (tests spell them out on purpose).

Usage: layout_check.py [source directory]; exits 1 listing every problem.
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[1])
problems = []

# The paths the page names.
page = (root / "Documentation" / "Architecture.md").read_text()
top = ("CMakeLists.txt", "Plugin/", "Filters/", "Readers/", "Representations/", "Testing/",
       "Documentation/", "scripts/", "README.md")
for path in sorted(set(re.findall(r"`([\w./-]+\.(?:txt|md|py|h|cxx|xml|module)|[\w./-]+/)`", page))):
    if "Drift" in path:
        continue
    if path.startswith(top):
        exists = (root / path.rstrip("/")).exists()
    elif "/" not in path:  # a file named by itself: it must exist somewhere in the tree
        exists = any(p for p in root.glob("*/**/" + path) if "build" not in p.parts)
    else:
        continue  # a generic folder name ("Core/")
    if not exists:
        problems.append("Documentation/Architecture.md names %s, which does not exist" % path)

# The core layer includes no VTK, ITK, GDCM or DCMTK header.
forbidden = re.compile(r'^\s*#\s*include\s*[<"](vtk|itk|gdcm|dcmtk|Q[A-Z])', re.M)
cores = [p for p in root.glob("*/**/Core") if p.is_dir() and "build" not in p.parts]
for core in cores:
    for source in core.rglob("*"):
        if source.suffix in (".h", ".cxx", ".in") and forbidden.search(source.read_text()):
            problems.append("%s is a core file but includes a VTK/ITK/GDCM header"
                            % source.relative_to(root))
    cmake = core / "CMakeLists.txt"
    if cmake.exists() and "angiofusion_add_core(" not in cmake.read_text():
        problems.append("%s does not build its core with angiofusion_add_core" % cmake.relative_to(root))
if not cores:
    problems.append("no Core/ folder found under %s" % root)

# Every VTK module is in the plugin.
plugin = (root / "Plugin" / "CMakeLists.txt").read_text()
for module in sorted(root.glob("*/*/vtk.module")):
    if module.parts[-3] not in ("Filters", "Readers", "Representations"):
        continue
    relative = module.relative_to(root).as_posix()
    name = re.search(r"NAME\s+(\S+)", module.read_text()).group(1)
    if ("../" + relative) not in plugin:
        problems.append("%s is not listed in Plugin/CMakeLists.txt's module files" % relative)
    if name not in plugin:
        problems.append("%s (%s) is not one of the plugin's MODULES" % (name, relative))

# Field-data names are written once.
names = dict(re.findall(r'constexpr const char\* (\w+) = "([^"]+)";',
                        (root / "Filters" / "Common" / "Core" / "afFieldNames.h").read_text()))
if not names:
    problems.append("Filters/Common/Core/afFieldNames.h defines no names")
pattern = re.compile(r'(?<!\\)"(%s)"' % "|".join(map(re.escape, names.values())))
accessor = re.compile(r"\b(GetArray|GetAbstractArray|GetColumnByName|SetName|AddValues|AddMatrix|"
                      r"AddString|FieldValues|RemoveArray|HasArray)\(")
for source in sorted(list(root.glob("*/**/*.cxx")) + list(root.glob("*/**/*.h"))):
    # Tests spell the names out on purpose: they check the public interface scripts read.
    if "build" in source.parts or "Testing" in source.parts or source.name == "afFieldNames.h":
        continue
    for number, line in enumerate(source.read_text().splitlines(), 1):
        code = line.split("//")[0]
        if code.lstrip().startswith("*"):
            continue
        match = pattern.search(code)
        if match and accessor.search(code):
            problems.append('%s:%d writes "%s"; say af::field::%s (afFieldNames.h)'
                            % (source.relative_to(root), number, match.group(1),
                               next(k for k, v in names.items() if v == match.group(1))))

for problem in problems:
    print("LAYOUT: " + problem)
print("%d core folders, %d field names checked; %d problems" % (len(cores), len(names), len(problems)))
sys.exit(1 if problems else 0)
