"""Where a robot description came from: :class:`RobotSource`, kept on the robot as ``Robot.source``."""

from __future__ import annotations

from dataclasses import dataclass

from ._validate import ModelError

KINDS = ("urdf", "toml", "builtin")


@dataclass(frozen=True)
class RobotSource:
    """Where a robot came from, as ``robot.source`` (None for a robot built in code).

    Set by :func:`kinedyn.load_robot` (a TOML or URDF file, a built-in arm's name) and by
    :func:`kinedyn.io.urdf_read.read_urdf`; kept by :meth:`Robot.replace` and its kin, and not part of
    a robot's equality (the same arm read from a URDF file or from the TOML file written from it is
    the same robot). :meth:`lines` says it as ``kinedyn robot`` prints it.

    Attributes
    ----------
    kind : {"urdf", "toml", "builtin"}
    file : str or None
        The file as it was given (a URDF read from text: "<string>"); None for a built-in arm.
    name : str or None
        The built-in arm's name (``"ur5e"``).
    citation : str or None
        A built-in arm: where its numbers come from (:func:`kinedyn.model.presets.builtin_source`).
    chain : tuple of str
        URDF: the links from the root link (the world frame) to the tip link (the tool frame).
    tip_given : bool
        URDF: True when the tip was chosen with ``tip=`` (``--tip``), False when taken by default.
    joints : tuple of str
        URDF: the names of the chain's moving joints, base to tip (joint i is q[i - 1]).
    notes : tuple of str
        URDF: what the import left out, held or changed (meshes, joints off the chain, ...).
    left_out : tuple of str
        URDF: the file's links that the arm does not keep as its own (those behind moving joints off the
        chain: held, or following a chain joint; their mass is in the chain links), which the URDF export
        leaves out and says so (a warning). TOML: the same, kept by the file's ``left_out_links`` (which
        :func:`kinedyn.save_robot` writes from them), so a TOML file saved from a URDF arm still says it.
    changed : tuple of str
        URDF: what :meth:`Robot.replace` changed since the file was read, among ``"tool"`` (the tool is no
        longer the tip link), ``"base"`` (the arm was moved in the root link's frame) and ``"links"``
        (other links, or renamed ones); :meth:`lines` says so.
    warnings : tuple of str
        URDF: what the import warned of (axes taken as parallel where angles were written short, lengths
        that look like millimetres, ...), each once, without the file name; :meth:`lines` leaves them out
        (the command line prints them as warnings already).
    """

    kind: str
    file: str | None = None
    name: str | None = None
    citation: str | None = None
    chain: tuple = ()
    tip_given: bool = False
    joints: tuple = ()
    notes: tuple = ()
    warnings: tuple = ()
    changed: tuple = ()
    left_out: tuple = ()

    def __post_init__(self):
        if self.kind not in KINDS:
            raise ModelError(f"source: kind must be one of {', '.join(KINDS)}, got {self.kind!r}")
        for key in ("chain", "joints", "notes", "warnings", "changed", "left_out"):
            object.__setattr__(self, key, tuple(str(x) for x in getattr(self, key)))

    @property
    def root(self) -> str | None:
        """URDF: the root link (the world frame), or None."""
        return self.chain[0] if self.chain else None

    @property
    def tip(self) -> str | None:
        """URDF: the tip link (the tool frame), or None."""
        return self.chain[-1] if self.chain else None

    def lines(self) -> list[str]:
        """Where the arm came from, as lines of text: the file (or the built-in arm and its source); for
        a URDF the chain, the root and tip and the import's notes (a ``note:`` each), wrapped at 110
        characters (a continued line is indented by 4). The joint names are the links' ``joint_name``."""
        if self.kind == "builtin":
            out = [f"built-in arm {self.name}"]
            return out + ([f"  source: {self.citation}"] if self.citation else [])
        import textwrap

        if self.kind == "toml":
            out = [f"read from {self.file} (kinedyn robot file)"]
            if self.left_out:  # (left_out_links: saved from a URDF arm)
                many = len(self.left_out) > 1
                are, their, them = ("are", "their", "them") if many else ("is", "its", "it")
                note = (f"not kept: the link{'s' if many else ''} {', '.join(self.left_out)} of the URDF file the arm "
                        f"was read from (left_out_links), behind moving joints off the chain, {are} not among the "
                        f"arm's own links and fixed links ({their} mass is in the chain links), so the URDF export "
                        f"leaves {them} out")
                out += textwrap.wrap(f"  note: {note}", width=110, subsequent_indent="    ", break_on_hyphens=False,
                                     break_long_words=False)
            return out
        links = self.chain if len(self.chain) <= 12 else self.chain[:3] + ("...",) + self.chain[-3:]
        how = "chosen with tip=" if self.tip_given else "the default"
        out = textwrap.wrap(f"read from {self.file} (URDF): chain {' -> '.join(links)}", width=110,
                            subsequent_indent="    ", break_on_hyphens=False, break_long_words=False)
        moved = " (the arm has been moved in it since: Robot.replace(base=...))" if "base" in self.changed else ""
        tool = (f"tip link {self.tip} was the tool frame ({how}) until the tool was replaced (Robot.replace(tool=...))"
                if "tool" in self.changed else f"tip link {self.tip} is the tool frame ({how})")
        out += textwrap.wrap(f"  root link {self.root} is the world frame{moved}; {tool}", width=110,
                             subsequent_indent="    ", break_on_hyphens=False, break_long_words=False)
        if "links" in self.changed:
            out.append("  the links have been changed since (Robot.replace(links=...)): the chain above is the file's")
        for note in self.notes:
            out += textwrap.wrap(f"  note: {note}", width=110, subsequent_indent="    ", break_on_hyphens=False,
                                 break_long_words=False)
        return out
