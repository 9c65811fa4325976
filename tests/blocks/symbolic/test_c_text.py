"""The one way text enters generated C (``blocks.symbolic.c_text``): a string literal holds exactly the
text's UTF-8 bytes and a comment stays a comment, checked by compiling them with the trigraphs on
(``-std=c99``) and running the program."""

import shutil
import subprocess

import pytest

from blocks.symbolic.c_text import c_comment, c_string

TEXTS = ['limit %.17g %s %n %', '"quoted" \\back', "*/ int injected = 42; /*", "??/ ??= ??( ??) ??' ??< ??! ??> ??-",
         "a newline\nand a tab\t, a carriage return\r, a bell\a, a NUL-free \x1b escape",
         "\u00e9t\u00e9 \u4e2d\u6587 \U0001f600", "octal then digits: \x01" + "234", "?", "", "\\", "\\\n"]
COMPILER = next((c for c in ("cc", "gcc", "clang") if shutil.which(c)), None)


def test_a_literal_is_ascii_and_escapes_what_could_bend_it():
    assert c_string('a"b\\c?d\ne\u00e9') == '"a\\"b\\\\c\\?d\\ne\\303\\251"'
    for text in TEXTS:
        literal = c_string(text)
        assert literal.isascii() and "\n" not in literal and "??" not in literal


def test_a_comment_keeps_no_star_question_mark_backslash_or_newline():
    assert c_comment("*/ int injected = 42; /*") == "_/ int injected = 42; /_"
    for text in TEXTS:
        inside = c_comment(text)
        assert not set(inside) & set("*?\\\n\r\"'") and inside.isascii() and len(inside) == len(text)


@pytest.mark.skipif(COMPILER is None, reason="no C compiler (cc, gcc, clang)")
def test_compiled_with_trigraphs_the_literals_print_the_texts_and_the_comments_hide_them(tmp_path):
    lines = ["#include <stdio.h>", "int injected = 0;", "int main(void) {"]
    for text in TEXTS:
        lines += [f"    /* {c_comment(text)} */", f'    fputs({c_string(text)}, stdout); fputc(0, stdout);']
    lines += ['    printf("%d", injected);', "    return 0;", "}"]
    source = tmp_path / "texts.c"
    source.write_text("\n".join(lines) + "\n", encoding="ascii")
    program = tmp_path / "texts"
    subprocess.run([COMPILER, "-std=c99", "-trigraphs", "-Wall", "-Werror", "-o", str(program), str(source)],
                   check=True, capture_output=True)
    out = subprocess.run([str(program)], check=True, capture_output=True).stdout
    *printed, injected = out.split(b"\0")
    assert printed == [t.encode("utf-8") for t in TEXTS]
    assert injected == b"0"
