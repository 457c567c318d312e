"""Which chain of a robot file's tree is the robot: the default tip is the arm's flange, not a gripper's finger.

A file (URDF, MJCF) is a tree of links joined by edges (a URDF joint; an MJCF body's joints). The default
chain runs from the base to `default_tip(...)`, chosen by this rule:

1. Gripper. A link is a *hand* when a movable edge below it is a gripper joint (a mimic joint, or one whose
   name contains finger, gripper, jaw, thumb, knuckle or claw), or when it is reached through at least one
   movable joint and two or more of its branches move, each with fewer movable joints than the chain from
   the base to it (a gripper's fingers; a torso's arms are longer than the torso and do not count).
2. Arm. The longest chain from the base that passes no refused edge (mimic, floating, planar, ball, free)
   and does not go below a hand: most movable joints, then most edges, then first in the file. Its last
   movable joint ends at link E.
3. Flange. From E, through fixed edges only, never into a hand or a finger-named link: the first link
   named like a tool flange (tool0, flange, ee_link, end_effector, eef, tool, in that order of preference,
   nearest first); else, when a hand hangs below E, the link it is mounted on; else the deepest link.
   When E is itself a hand (the arm's last joint carries the fingers), the tip is E.

So panda → panda_link8 (panda_hand is the hand), ur5 → tool0, kinova → j2s6s200_end_effector.
"""

from __future__ import annotations

import re

GRIPPER = re.compile(r"finger|gripper|jaw|thumb|knuckle|claw", re.IGNORECASE)
FLANGE = [re.compile(p, re.IGNORECASE) for p in (r"tool0", r"flange", r"ee_link", r"end_?effector", r"eef", r"tool")]


def _is_gripper_edge(e, moving) -> bool:
    return moving(e) > 0 and (getattr(e, "mimic", None) is not None or bool(GRIPPER.search(e.name)))


def hands(base: str, children: dict, moving) -> set:
    """The hand links below base (rule 1)."""
    depth, order, stack = {base: 0}, [], [base]
    while stack:
        n = stack.pop()
        order.append(n)
        for e in children[n]:
            depth[e.child] = depth[n] + moving(e)
            stack.append(e.child)
    below = {}  # most movable joints on a path below a link
    for n in reversed(order):
        below[n] = max((moving(e) + below[e.child] for e in children[n]), default=0)
    out = set()
    for n in order:
        if any(_is_gripper_edge(e, moving) for e in children[n]):
            out.add(n)
            continue
        branches = [moving(e) + below[e.child] for e in children[n] if moving(e) + below[e.child] > 0]
        if depth[n] >= 1 and len(branches) >= 2 and max(branches) < depth[n]:
            out.add(n)
    return out


def default_tip(base: str, links: list, children: dict, *, moving, refused) -> str:
    """The tip link of the default chain below `base` (see the module docstring). links: every link name in
    file order; children[link]: its edges (.name, .child, optional .mimic); moving(edge): its number of
    movable joints; refused(edge): why a chain cannot pass it, or None. If no chain below base moves without
    a refused edge, the longest chain through one (which loading then refuses, naming the edge)."""
    order = {n: i for i, n in enumerate(links)}
    hand = hands(base, children, moving)

    def longest(through_refused: bool):
        best, best_key, end_of = base, None, {base: base}
        stack = [(base, 0, 0)]
        while stack:
            n, moves, depth = stack.pop()
            key = (moves, depth, -order[n])
            if best_key is None or key > best_key:
                best, best_key = n, key
            if n in hand and not through_refused:
                continue
            for e in children[n]:
                if through_refused or not refused(e):
                    end_of[e.child] = e.child if moving(e) else end_of[n]
                    stack.append((e.child, moves + moving(e), depth + 1))
        return best, best_key[0], end_of

    tip, moves, end_of = longest(False)
    if not moves:
        return longest(True)[0]
    arm_end = end_of[tip]
    if arm_end in hand:
        return arm_end
    candidates, mounted, stack = [], None, [(arm_end, 0)]
    while stack:  # fixed edges below the arm's end, breadth first, in file order
        n, depth = stack.pop(0)
        candidates.append((n, depth))
        for e in sorted(children[n], key=lambda e: order[e.child]):
            if moving(e) or refused(e):
                continue
            if e.child in hand:
                mounted = n if mounted is None else mounted
            elif not GRIPPER.search(e.child):
                stack.append((e.child, depth + 1))
    for pattern in FLANGE:
        named = [n for n, _ in candidates if pattern.search(n)]
        if named:
            return named[0]
    if mounted is not None:
        return mounted
    return max(candidates, key=lambda c: (c[1], -order[c[0]]))[0]
