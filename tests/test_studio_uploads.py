"""What a browser may send the studio: a plain SVG is taken; anything else is refused."""

from __future__ import annotations

import pytest

import pandapen as pp
from pandapen.studio import MAX_SVG_ELEMENTS, MAX_UPLOAD_BYTES, checked_svg

pytest.importorskip("defusedxml")

SQUARE = (
    b'<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><path d="M0 0H9V9Z"/></svg>'
)


def test_a_plain_svg_is_taken_unchanged() -> None:
    assert checked_svg("square.svg", SQUARE) == SQUARE


BILLION_LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>
<svg xmlns="http://www.w3.org/2000/svg"><text>&lol3;</text></svg>"""
EXTERNAL = b"""<?xml version="1.0"?>
<!DOCTYPE svg [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<svg xmlns="http://www.w3.org/2000/svg"><text>&secret;</text></svg>"""


@pytest.mark.parametrize(
    ("content", "said"),
    [
        (b"", "an empty file"),
        (BILLION_LAUGHS, "document type or entities"),
        (EXTERNAL, "document type or entities"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "not an XML file"),
        (b"<html><body>hello</body></html>", "an XML file of <html>"),
        (b"<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0", "not an XML file"),
    ],
    ids=["empty", "billion-laughs", "external-entity", "png", "html", "truncated"],
)
def test_what_is_not_a_plain_svg_is_refused_in_one_line(content: bytes, said: str) -> None:
    with pytest.raises(pp.InvalidParameterError) as error:
        checked_svg("upload.svg", content)
    assert said in str(error.value)
    assert "\n" not in str(error.value)


def test_a_file_too_large_is_refused_before_it_is_parsed() -> None:
    padding = b" " * (MAX_UPLOAD_BYTES + 1 - len(SQUARE))
    with pytest.raises(pp.InvalidParameterError, match="at most 5 MB"):
        checked_svg("big.svg", SQUARE[:-6] + padding + b"</svg>")


def test_an_svg_with_too_many_elements_is_refused() -> None:
    paths = b"<path d='M0 0H1'/>" * MAX_SVG_ELEMENTS
    content = b"<svg xmlns='http://www.w3.org/2000/svg'>" + paths + b"</svg>"
    assert len(content) < MAX_UPLOAD_BYTES
    with pytest.raises(pp.InvalidParameterError, match=f"at most {MAX_SVG_ELEMENTS} elements"):
        checked_svg("many.svg", content)
