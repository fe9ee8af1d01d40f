"""Catalogue of every claim in the paper "Guaranteed Escape for a Bouncing Robot in Pipe Chains".

Source: /work/shared/paper/guaranteed-escape-pipe-chains.tex; model contract: SPEC.md (which
decides wherever the paper is vague or contradicts itself).

Each Statement quotes the paper verbatim (whitespace collapsed), formalises it under SPEC.md
(corners stop the robot; the paper's single pipe with End Block [l0, l0+1] and exit at the
bottom of its right end is ``lengths [L], exit "right"`` with L = l0 + 1; the robot enters at
(0, y0) heading up with direction (s, +1), s = tan(alpha)), lists the readings where the paper
contradicts itself (first = primary), names the checking method, and gives an assessment.

All counterexamples quoted in ``suspicion`` were computed with an independent throwaway exact
simulator (fractions.Fraction, and exact arithmetic in Q(sqrt d) for algebraic slopes), not
with the project's solver; they are to be re-checked with the engine.

Method prefixes: "endblock-z3", "chain-z3", "engine-search", "engine-exhaustive",
"definition"; the text after the colon is the one-line plan.
"""

from dataclasses import dataclass

KINDS = ("theorem", "lemma", "corollary", "observation", "remark", "definition", "table-row")
METHODS = ("endblock-z3", "chain-z3", "engine-search", "engine-exhaustive", "definition")


# the End Block notation shared by every End Block claim
EB_NOTATION = (
    "EB notation (SPEC): single pipe = {lengths:[L], turns:[], exit:'right'}, L = l0+1, "
    "pipe [0,L]x[0,1], exit window (l0,L)x{0}, end face x=L a wall, corners "
    "(0,0),(0,1),(l0,0),(L,0),(L,1) ((l0,1) is NOT a corner). Start (0,y0), 0<y0<1, "
    "direction (s,+1), s = tan(alpha). u = x - l0. eps_B = Rem(l0 + y0*s, 2s) in [0,2s). "
    "Bottom entry: 0 < eps_B < s (ascending across x=l0 at height eps_B/s). Top entry: s "
    "<= eps_B < 2s, eps_T = eps_B - s = Rem(l0-(1-y0)s, 2s) in [0,s) (descending across "
    "x=l0 at height 1 - eps_T/s; eps_T = 0 is a top bounce exactly at (l0,1)). eps_B = 0: "
    "corner (l0,0). "
)


@dataclass(frozen=True)
class Statement:
    id: str
    kind: str  # "theorem", "lemma", "corollary", "observation", "remark", "definition", "table-row"
    title: str  # the paper's name
    statement: str  # the paper's statement, quoted verbatim (LaTeX kept)
    formalization: str  # in words and as a formula, under SPEC.md's model
    readings: tuple[str, ...]  # conflicting readings; the first is the one to check primarily
    method: str  # "<method>: <one-line plan>"
    suspicion: str  # assessment: true / false (with counterexample and repair) / caveat

    @property
    def method_kind(self) -> str:
        return self.method.split(":", 1)[0].strip()



STATEMENTS: tuple[Statement, ...] = (
    Statement(
        id="def:symmetric_bounce",
        kind="definition",
        title=(
            "Symmetric Bounce"
        ),
        statement=(
            "When a robot collides with a wall, it undergoes a \\emph{symmetric bounce}. The "
            "\\emph{incident angle} is the angle between the incoming trajectory and the wall's "
            "normal; the \\emph{reflected angle} is the angle between the outgoing trajectory "
            "and the wall's normal. A symmetric bounce requires the incident angle to equal the "
            "reflected angle, following the classical specular reflection law."
        ),
        formalization=(
            "In words: at a wall point that is not a corner the robot reflects specularly; a "
            "horizontal wall flips the y-component, a vertical wall the x-component; touching "
            "any polygon vertex (incl. the 4 opening endpoints, outer-bend corners, reflex "
            "corners, grazing included) stops it (SPEC). Formula: horizontal wall (vx,vy) -> "
            "(vx,-vy); vertical wall (vx,vy) -> (-vx,vy); |angle_in to normal| = |angle_out to "
            "normal|."
        ),
        readings=(
            (
                "specular reflection plus SPEC's corner rule (corners = all polygon vertices, "
                "incl. opening endpoints)"
            ),
            (
                "paper's robot model: 'if it hits a corner, it stops' without saying which "
                "points are corners (e.g. whether (l0,0), an exit endpoint collinear with the "
                "bottom wall, is one)"
            ),
        ),
        method=(
            "definition: nothing to check; the engine's reflection rule is exercised by SPEC's "
            "worked cases."
        ),
        suspicion=(
            "True (definition), consistent with SPEC. The paper never lists the corners; SPEC "
            "does (all polygon vertices incl. exit endpoints (l0,0),(L,0)), and that choice "
            "falsifies several 'guaranteed exit' claims below (rmk:special_case, lemma:shallow, "
            "thm:pi4_chain)."
        ),
    ),
    Statement(
        id="sec:terminology/definition-endblock",
        kind="definition",
        title=(
            "End Block and single-pipe setting"
        ),
        statement=(
            "We model the robot as a point undergoing symmetric bounces "
            "(Definition~\\ref{def:symmetric_bounce}) in a two-dimensional rectangular pipe of "
            "dimensions $L \\times 1$ (scaled so the pipe width is~$1$), with $L \\geq 2$. We "
            "consider a pipe with an opening on the left side and an opening on the bottom at "
            "the right end (Figure~\\ref{fig:bounce}). Let $l_0$ denote the horizontal distance "
            "from the left opening to the left edge of the right opening. The robot starts at "
            "height $y_0 \\in [0,1]$ with angle $\\alpha \\in (0, \\pi/2)$ measured clockwise "
            "from the vertical. Between consecutive bounces on opposite walls, the robot travels "
            "a horizontal distance of $\\tan\\alpha$. [...] We define the \\emph{End Block} (EB) "
            "as the unit square $[l_0,\\, l_0+1]\\times[0,1]$ at the right end of the pipe, "
            "whose bottom edge is the exit."
        ),
        formalization=(
            EB_NOTATION + "Formula: pipe = [0,l0+1]x[0,1]; EB = [l0,l0+1]x[0,1]; exit = "
            "{(x,0): l0<x<l0+1}; start (0,y0) with velocity (s,1); horizontal travel between "
            "bounces on opposite walls = s = tan(alpha)."
        ),
        readings=(
            (
                "SPEC: y0 in the open interval (0,1), L = l0+1 >= 1, exit = interior of the EB's "
                "bottom edge, (l0,0),(L,0),(L,1) corners"
            ),
            (
                "paper literal: y0 in the closed [0,1] (y0 = 0 or 1 starts on an entrance "
                "corner), L >= 2"
            ),
        ),
        method=(
            "definition: nothing to check (the solver's geometry must produce exactly these "
            "walls and corners for lengths [L], exit 'right')."
        ),
        suspicion=(
            "Consistent with SPEC (which adopts it), except y0 in [0,1] closed and L >= 2; SPEC "
            "uses 0<y0<1 and L >= 1. Note (l0,1) is not a corner (the top wall continues) but "
            "(l0,0) is (exit endpoint)."
        ),
    ),
    Statement(
        id="sec:terminology/definition-epsB",
        kind="definition",
        title=(
            "epsilon_B"
        ),
        statement=(
            "We write $\\operatorname{Rem}(a,b) = a - b\\lfloor a/b\\rfloor$. The horizontal "
            "distance from the last bounce on the bottom wall before the EB to the EB's left "
            "boundary is $\\epsilon_B = \\operatorname{Rem}(y_0 \\tan\\alpha + l_0,\\; "
            "2\\tan\\alpha)$,"
        ),
        formalization=(
            "In words: l0 - eps_B is the x-coordinate of the last (possibly virtual) bottom "
            "contact of the unfolded ray before x = l0; the virtual contact before the entrance "
            "is at x = -y0*s. Formula: eps_B = (l0 + y0 s) - 2s*floor((l0 + y0 s)/(2s)) in "
            "[0,2s); bottom entry iff 0 < eps_B < s; eps_B = 0 iff the robot hits the corner "
            "(l0,0); top entry iff s <= eps_B < 2s."
        ),
        readings=(
            (
                "last bottom contact may be virtual (at x = -y0 s, before the entrance) when no "
                "real bottom bounce precedes the EB; then eps_B = l0 + y0 s"
            ),
            (
                "literal 'last bounce on the bottom wall' (a real bounce): undefined when l0 + "
                "y0 s < 2s"
            ),
        ),
        method=(
            "engine-search: on a rational grid compare l0 - eps_B with the x of the last "
            "simulated bottom bounce before x = l0 (or -y0 s if there is none)."
        ),
        suspicion=(
            "True as a formula for the (possibly virtual) last bottom contact. Caveat: eps_B = 0 "
            "is a corner hit at (l0,0) under SPEC, a case every bottom-entry row of the table "
            "ignores; and eps_B >= s means the robot enters the EB from the top although eps_B "
            "is still defined."
        ),
    ),
    Statement(
        id="sec:terminology/definition-epsT",
        kind="definition",
        title=(
            "epsilon_T"
        ),
        statement=(
            "and the last bounce on the top wall is $\\epsilon_T = "
            "\\operatorname{Rem}(\\frac{(l_0 - (1-y_0)\\tan\\alpha)}{2\\tan\\alpha})$. See "
            "Figure \\ref{fig:bounce}. [Appendix:] Let $\\epsilon_T$ be the signed horizontal "
            "coordinate of the next virtual bottom bounce after the initial top bounce, which is "
            "exactly $\\operatorname{Rem}\\frac{(l_0 - (1-y_0)\\tan\\alpha)}{2\\tan\\alpha}$."
        ),
        formalization=(
            "In words (reading a): eps_T is the distance from the last (possibly virtual) top "
            "contact before x = l0 to x = l0. Formula: (a) eps_T = Rem(l0 - (1-y0)s, 2s) in "
            "[0,2s), and eps_T = Rem(eps_B - s, 2s), so for top entry eps_T = eps_B - s in "
            "[0,s); (b) eps_T = frac((l0-(1-y0)s)/(2s)) = eps_T^(a)/(2s); (c) eps_T = s - "
            "eps_T^(a) = u of the next virtual bottom contact."
        ),
        readings=(
            (
                "(a) Rem(l0 - (1-y0)s, 2s): distance, analogous to eps_B and to Fig. bounce"
            ),
            (
                "(b) one-argument Rem read as the fractional part of (l0-(1-y0)s)/(2s)"
            ),
            (
                "(c) appendix: 'signed horizontal coordinate of the next virtual bottom bounce "
                "after the initial top bounce' = s - eps_T^(a)"
            ),
        ),
        method=(
            "engine-search: compare each reading with the simulated last top bounce / next "
            "bottom crossing on a rational grid; the readings feed rows 7-9."
        ),
        suspicion=(
            "Self-contradictory: Rem is written with one argument (so the modulus is missing), "
            "and the appendix calls eps_T a different quantity (s - eps_T^(a)) while claiming it "
            "is 'exactly' the same formula. Reading (a) is the only one consistent with eps_B "
            "and the figure. Under every reading rows 7 and 8 are false (see those rows)."
        ),
    ),
    Statement(
        id="sec:terminology/remark",
        kind="remark",
        title=(
            "At most two reflections in the End Block"
        ),
        statement=(
            "Since two adjacent sides of the EB are open, the robot can make at most two "
            "reflections within the EB before exiting or returning."
        ),
        formalization=(
            "In words: during one visit to the EB (from reaching x = l0 moving right until it "
            "crosses the exit, touches a corner or crosses x = l0 leftwards) the robot makes at "
            "most two wall reflections at points with x >= l0. Formula: forall L,y0,s: #{bounces "
            "b in visit: b.x >= l0} <= 2 (an entry top bounce exactly at (l0,1) when eps_B = s "
            "counted as the entry). Possible EB sequences: Top,Side / Side,Top / Top / Side / "
            "none."
        ),
        readings=(
            (
                "count reflections with x >= l0, entry bounce at (l0,1) not counted"
            ),
            (
                "count including an entry bounce at (l0,1) (Top entry with eps_T = 0): still <= 2"
            ),
            (
                "'returning' = crossing x = l0 leftwards (not necessarily reaching the entrance)"
            ),
        ),
        method=(
            "endblock-z3: encode the EB from first principles (entry point on u=0, direction "
            "(s,+-1), walls y=1 and u=1, exit 0<u<1 on y=0) and prove no third reflection before "
            "leaving; cross-check on the rational grid."
        ),
        suspicion=(
            "True. Brute force over 29,920 rational (L,y0,s) gives at most 2 EB reflections; "
            "algebraically the ray can meet the top wall and the side wall at most once each "
            "before leaving through the bottom or the left side."
        ),
    ),
    Statement(
        id="rmk:special_case",
        kind="remark",
        title=(
            "alpha = pi/4 special case"
        ),
        statement=(
            "The case $\\alpha = \\pi/4$ ($\\tan\\alpha = 1$) guarantees exit from any single "
            "rectangular pipe segment~\\cite{Kundu2024Escape} and, consequently, from any pipe "
            "chain (Theorem~\\ref{thm:pi4_chain}). It is therefore treated as a guaranteed-exit "
            "case."
        ),
        formalization=(
            "In words: with slope 1 every single pipe (and every chain) is exited. Formula: "
            "forall L >= 1 (paper: >= 2), forall 0<y0<1: outcome({lengths:[L], exit:'right'}, "
            "y0, s=1) = exit; and forall valid chains: outcome(chain, y0, 1) = exit."
        ),
        readings=(
            (
                "SPEC corner rule: 'guaranteed exit' means outcome == exit"
            ),
            (
                "'exits' = not returned (exit or corner both count): then true, since at s = 1 "
                "no EB case is a miss"
            ),
            (
                "'exits' = leaves through some opening (exit or entrance)"
            ),
            (
                "corners ignored (the cited source's convention)"
            ),
        ),
        method=(
            "engine-search: decide lengths [L] exit right slope 1 for L in (1/2)Z, y0 in "
            "(1/12)Z; the SPEC worked case [11/2], y0 1/2 is the counterexample; then exhaust "
            "integer chains."
        ),
        suspicion=(
            "False under SPEC. Counterexample (SPEC worked case): lengths [11/2], turns [], exit "
            "right, y0 1/2, slope 1, heading up -> corner at (11/2, 0) after 5 bounces. In "
            "general at s = 1 the single pipe exits iff L + y0 is not an integer (else a corner "
            "is hit). Repaired: 'alpha = pi/4 exits any single pipe or chain whose lengths are "
            "integers' (every trajectory line is x +- y = c with c = +-y0 mod 1 while all "
            "corners are integer points, so no corner is touched; 2450 random integer chains "
            "with k <= 5 all exited in a single pass). Under the 'not returned' reading the "
            "remark is true."
        ),
    ),
    Statement(
        id="thm:classification",
        kind="theorem",
        title=(
            "Complete classification"
        ),
        statement=(
            "Assume the robot has entered the End Block from either the bottom or the top. Then "
            "exactly one of the nine bouncing patterns in Table~\\ref{tab:robot_cases_final} "
            "occurs. Moreover, the sequence Bottom $\\to$ Side $\\to$ Top $\\to$ Exit (Case~4) "
            "is impossible."
        ),
        formalization=(
            EB_NOTATION + "Claim: for every (L, y0, s) (s != 1 per the text, though nothing "
            "changes at s = 1) the EB visit realises exactly one of the nine sequences of Table "
            "tab:robot_cases_final, Case 4 never, and (reading 2) the realised row is the one "
            "whose Condition holds. Formula: forall L,y0,s: seq(L,y0,s) in {C1,...,C9} \\ {C4} "
            "and for each row r: entry_r and cond_r(eps_B, eps_T, s) => seq = C_r."
        ),
        readings=(
            (
                "pattern enumeration only (sequences, ignoring the Condition column), SPEC "
                "corners"
            ),
            (
                "with the Condition column: each (L,y0,s) satisfies exactly one row's condition "
                "and realises that row"
            ),
            (
                "corners ignored (paper's model silent on which points are corners)"
            ),
        ),
        method=(
            "endblock-z3: encode the EB geometry from first principles (entry at u=0 with height "
            "eps_B/s ascending or 1-eps_T/s descending; walls y=1, u=1; exit 0<u<1, y=0; corners "
            "(0,0),(1,0),(1,1)) and ask Z3 for a point matching no row or two rows; cross-check "
            "with the engine on a rational grid."
        ),
        suspicion=(
            "False under SPEC (the 'Case 4 impossible' part is TRUE). Corners stop the robot in "
            "patterns that are none of the nine: lengths [5], exit right, y0 1/2, slope 2 -> "
            "corner (5,1) after 2 bounces (s = 1+eps_B, eps_B = 1; SPEC worked case); [5], y0 "
            "1/2, slope 2/3 -> corner (5,0) after 7 bounces (2s = 1+eps_B); [5], y0 1/2, slope "
            "8/19 -> corner (4,0) after 9 bounces (eps_B = 0); [5], y0 1/3, slope 3 -> corner "
            "(5,0) after 1 bounce. The Condition column is not a partition (rows 2 and 3 "
            "identical, rows 7/8 wrong, row 9 without condition). Case 4: side first needs s > "
            "1+eps_B, exit after side and top needs s < 1+eps_B/2, contradictory since eps_B >= "
            "0 (never observed on the grid). Repaired table (checked against brute force on "
            "29,920 grid points, zero mismatches): eps_B = 0 -> corner (l0,0). Bottom entry "
            "0<eps_B<s: 2s < 1+eps_B Case 1 (exit at u = 2s-eps_B); 2s = 1+eps_B corner (L,0); "
            "(1+eps_B)/2 < s < 1+eps_B/2 Case 2 (exit at u = 2+eps_B-2s); s = 1+eps_B/2 corner "
            "(l0,0); 1+eps_B/2 < s < 1+eps_B Case 3; s = 1+eps_B corner (L,1); 1+eps_B < s <= "
            "2+eps_B Case 5; s > 2+eps_B Case 6. Top entry (eps_T = eps_B - s in [0,s)): s < "
            "1+eps_T Case 9 (exit at u = s-eps_T); s = 1+eps_T corner (L,0); 1+eps_T < s < "
            "2+eps_T Case 8 (exit at u = 2+eps_T-s); s = 2+eps_T corner (l0,0); s > 2+eps_T Case "
            "7."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case1",
        kind="table-row",
        title=(
            "Case 1: Bot->Top, exit"
        ),
        statement=(
            "1 & Bot$\\to$Top & \\checkmark & $t \\le (1{+}\\epsilon_B)/2$, \\, $\\alpha < "
            "\\pi/4$ [columns: Case & Sequence & Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Bottom entry and s <= (1+eps_B)/2 and s < 1 ==> EB sequence "
            "Bot->Top->Exit: top bounce at u = s - eps_B in (0,1), then the robot crosses the "
            "exit at u = 2s - eps_B in (0,1); single-pipe outcome exit. Formula: 0<eps_B<s and "
            "2s <= 1+eps_B and s<1 => seq = Bot>Top>Exit; converse: seq = Bot>Top>Exit => "
            "condition."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "precondition as in the appendix 'enters from the bottom (i.e., eps_B <= tan "
                "alpha)': 0 <= eps_B <= s (eps_B = 0 is the corner (l0,0); eps_B = s is a top "
                "bounce at (l0,1))"
            ),
            (
                "no precondition: the Condition column alone selects the row"
            ),
            (
                "corners ignored (paper's model never says which points are corners)"
            ),
            (
                "'checkmark' = not returned (a corner counts as success) instead of outcome exit"
            ),
        ),
        method=(
            "endblock-z3: prove (0<eps_B<s and 2s<1+eps_B) => Case 1, and obtain models for 2s = "
            "1+eps_B (corner (L,0)) and eps_B = 0 (corner (l0,0)); engine cross-check on the "
            "rational grid."
        ),
        suspicion=(
            "False at the boundary under SPEC (caveat-level). At s = (1+eps_B)/2 the robot lands "
            "exactly on the corner (L,0): lengths [5], exit right, y0 1/2, slope 2/3 (eps_B = "
            "1/3) -> corner (5,0) after 7 bounces. eps_B = 0 (corner (l0,0) at entry) also "
            "satisfies the condition: [5], y0 1/2, slope 8/19 -> corner (4,0) after 9 bounces. "
            "Without the bottom-entry precondition the row mislabels top entries: [11/2], y0 "
            "1/2, slope 1/2 satisfies it but is Top->Exit (Case 9). The 'alpha < pi/4' is "
            "redundant (2s <= 1+eps_B < 1+s forces s < 1). The converse (Case 1 => condition) "
            "holds on the whole grid. Repaired: Case 1 <=> 0 < eps_B < s and 2s < 1+eps_B "
            "(strict)."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case2",
        kind="table-row",
        title=(
            "Case 2: Bot->Top->Side, exit"
        ),
        statement=(
            "2 & Bot$\\to$Top$\\to$Side & \\checkmark & $(1{+}\\epsilon_B)/2 < t \\le "
            "1{+}\\epsilon_B$ \\textsuperscript{$\\dagger$} [columns: Case & Sequence & Exit? & "
            "Condition ($t = \\tan\\alpha$)] [footnote: {\\scriptsize $\\dagger$\\,Cases 2 \\& 3 "
            "share the same $\\alpha$-range; exit depends on starting point.}]"
        ),
        formalization=(
            EB_NOTATION + "Bottom entry and (1+eps_B)/2 < s <= 1+eps_B ==> EB sequence "
            "Bot->Top->Side, then (Case 2) the robot crosses the exit at u = 2 + eps_B - 2s in "
            "(0,1). Formula: 0<eps_B<s and (1+eps_B)/2 < s <= 1+eps_B => seq = Bot>Top>Side>Exit "
            "(reading 1) or seq in {Bot>Top>Side>Exit, Bot>Top>Side>Miss} (reading 2)."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "row 2 as an exit criterion: condition => Case 2"
            ),
            (
                "rows 2 and 3 jointly (dagger footnote): condition => Bot->Top->Side, exit or "
                "miss 'depends on starting point'"
            ),
            (
                "non-strict upper bound s <= 1+eps_B (paper) vs strict"
            ),
        ),
        method=(
            "endblock-z3: search models of the condition with a miss, with s = 1+eps_B (corner "
            "(L,1)) and with s = 1+eps_B/2 (corner (l0,0)); engine cross-check."
        ),
        suspicion=(
            "False. (i) Upper boundary s = 1+eps_B is the corner (L,1) with no top bounce: SPEC "
            "worked case lengths [5], exit right, y0 1/2, slope 2 -> corner (5,1) after 2 "
            "bounces. (ii) As an exit criterion it fails on an open set: [5], y0 1/2, slope 7/4 "
            "(eps_B = 11/8, condition holds) is Case 3 and returns at (0,3/14) after 7 bounces. "
            "(iii) s = 1+eps_B/2 is the corner (l0,0): [5], y0 1/4, slope 8/5 (eps_B = 6/5) -> "
            "corner (4,0) after 4 bounces. (iv) 'Exit depends on starting point' is vague: it is "
            "decided by s vs 1+eps_B/2. Repaired: Case 2 <=> 0<eps_B<s and (1+eps_B)/2 < s < "
            "1+eps_B/2."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case3",
        kind="table-row",
        title=(
            "Case 3: Bot->Top->Side, miss"
        ),
        statement=(
            "3 & Bot$\\to$Top$\\to$Side & $\\times$ & $(1{+}\\epsilon_B)/2 < t \\le "
            "1{+}\\epsilon_B$ \\textsuperscript{$\\dagger$} [columns: Case & Sequence & Exit? & "
            "Condition ($t = \\tan\\alpha$)] [footnote: {\\scriptsize $\\dagger$\\,Cases 2 \\& 3 "
            "share the same $\\alpha$-range; exit depends on starting point.}]"
        ),
        formalization=(
            EB_NOTATION + "Bottom entry and (1+eps_B)/2 < s <= 1+eps_B ==> EB sequence "
            "Bot->Top->Side, then (Case 3) the robot leaves the EB leftwards (landing abscissa 2 "
            "+ eps_B - 2s < 0) and does not exit on this visit. Formula: 0<eps_B<s and "
            "(1+eps_B)/2 < s <= 1+eps_B => seq = Bot>Top>Side>Miss (reading 1)."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "row 3 as a miss criterion: condition => Case 3"
            ),
            (
                "rows 2 and 3 jointly (dagger): condition => Bot->Top->Side"
            ),
            (
                "'x' = returned through the entrance (single pipe) vs merely leaves the EB"
            ),
        ),
        method=(
            "endblock-z3: search models of the condition with an exit (Case 2) or a corner; "
            "engine cross-check."
        ),
        suspicion=(
            "False as a criterion: [5], exit right, y0 1/2, slope 1 satisfies the condition "
            "(eps_B = 1/2) but is Case 2 and exits at (9/2,0) after 6 bounces (SPEC worked "
            "case); the upper boundary is the corner (5,1) for [5], y0 1/2, slope 2. After a "
            "genuine Case 3 miss the single pipe need not end 'returned': [2], y0 1/4, slope "
            "16/7 -> corner (0,0) after 2 bounces. Repaired: Case 3 <=> 0<eps_B<s and 1+eps_B/2 "
            "< s < 1+eps_B."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case4",
        kind="table-row",
        title=(
            "Case 4: Bot->Side->Top->Exit impossible"
        ),
        statement=(
            "4 & Bot$\\to$Side$\\to$Top & --- & \\textbf{Impossible} [columns: Case & Sequence & "
            "Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "No (L,y0,s) realises Bot->Side->Top->Exit. Formula: forall "
            "L,y0,s: 0<eps_B<s and s > 1+eps_B => landing abscissa after side and top bounces 2 "
            "+ eps_B - 2s <= 0 (indeed < -eps_B), so the robot cannot reach the exit."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "impossibility of the sequence under SPEC"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "endblock-z3: prove unsat of (0<eps_B<s, s>1+eps_B, 0 < 2+eps_B-2s < 1); engine grid "
            "never shows the pattern."
        ),
        suspicion=(
            "True. Algebra: side-first needs s > 1+eps_B, so 2+eps_B-2s < -eps_B <= 0; the "
            "pattern was never observed on the 29,920-point grid. (The appendix proof reuses the "
            "Case 2/3 landing formula, which happens to be the same expression by unfolding.)"
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case5",
        kind="table-row",
        title=(
            "Case 5: Bot->Side->Top, miss"
        ),
        statement=(
            "5 & Bot$\\to$Side$\\to$Top & $\\times$ & $1{+}\\epsilon_B < t \\le 2{+}\\epsilon_B$ "
            "[columns: Case & Sequence & Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Bottom entry and 1+eps_B < s <= 2+eps_B ==> side bounce at height "
            "(1+eps_B)/s, top bounce at u = 2+eps_B-s in [0,1), then the robot leaves the EB "
            "leftwards (miss). Formula: 0<eps_B<s and 1+eps_B < s <= 2+eps_B <=> seq = "
            "Bot>Side>Top>Miss."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "precondition as in the appendix 'enters from the bottom (i.e., eps_B <= tan "
                "alpha)': 0 <= eps_B <= s (eps_B = 0 is the corner (l0,0); eps_B = s is a top "
                "bounce at (l0,1))"
            ),
            (
                "no precondition: the Condition column alone selects the row"
            ),
        ),
        method=(
            "endblock-z3: prove both directions over the EB geometry; engine cross-check."
        ),
        suspicion=(
            "True for eps_B > 0 (no violation in either direction on the grid). Caveats: eps_B = "
            "0 satisfies the condition for 1 < s <= 2 but is the corner (l0,0) at entry ([5], y0 "
            "1/2, slope 8/7 -> corner (4,0) after 3 bounces); at s = 2+eps_B the top bounce is "
            "exactly at (l0,1) on the EB boundary (not a corner); after the miss the single pipe "
            "may end at an entrance corner ([5/2], y0 5/6, slope 6/5 -> corner (0,1) after 5 "
            "bounces) instead of 'returned'."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case6",
        kind="table-row",
        title=(
            "Case 6: Bot->Side, miss"
        ),
        statement=(
            "6 & Bot$\\to$Side & $\\times$ & $t > 2{+}\\epsilon_B$ [columns: Case & Sequence & "
            "Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Bottom entry and s > 2+eps_B ==> a single side bounce, then the "
            "robot leaves the EB leftwards before reaching the top (miss). Formula: 0<eps_B<s "
            "and s > 2+eps_B <=> seq = Bot>Side>Miss."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "precondition as in the appendix 'enters from the bottom (i.e., eps_B <= tan "
                "alpha)': 0 <= eps_B <= s (eps_B = 0 is the corner (l0,0); eps_B = s is a top "
                "bounce at (l0,1))"
            ),
            (
                "no precondition: the Condition column alone selects the row"
            ),
        ),
        method=(
            "endblock-z3: prove both directions; engine cross-check."
        ),
        suspicion=(
            "True for eps_B > 0 (no violation on the grid). Caveats: eps_B = 0 is the corner "
            "(l0,0): [5], y0 1/2, slope 8/3 -> corner (4,0) after 1 bounce; after the miss the "
            "single pipe may end at an entrance corner: [2], y0 1/7, slope 14/3 -> corner (0,1) "
            "after 1 bounce. The appendix writes this sequence 'Bottom -> Side -> Side -> Miss', "
            "inconsistent with the table (a second side bounce is impossible)."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case7",
        kind="table-row",
        title=(
            "Case 7: Top->Side, miss"
        ),
        statement=(
            "7 & Top$\\to$Side & $\\times$ & $t \\le (1{+}\\epsilon_T)/2$ [columns: Case & "
            "Sequence & Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Top entry (eps_T in [0,s)) and s <= (1+eps_T)/2 ==> "
            "Top->Side->Miss (one side bounce, then leaves the EB leftwards). Formula: s <= "
            "eps_B < 2s and s <= (1+eps_T)/2 => seq = Top>Side>Miss; converse seq = "
            "Top>Side>Miss => condition."
        ),
        readings=(
            (
                "eps_T = Rem(l0 - (1-y0)s, 2s) (distance from the last top contact to x=l0, as "
                "in Fig. bounce); top entry s <= eps_B < 2s, i.e. eps_T in [0,s); SPEC corners"
            ),
            (
                "one-argument Rem read as a fractional part: eps_T = frac((l0-(1-y0)s)/(2s)) in "
                "[0,1)"
            ),
            (
                "appendix: eps_T = signed u-coordinate of the next virtual bottom contact after "
                "the top bounce = s - Rem(l0-(1-y0)s, 2s)"
            ),
            (
                "appendix conditions instead of the table: Top->Side->Exit iff 0 < eps_T <= "
                "(1+eps_T)/2 (i.e. 0 < eps_T <= 1); Top->Side->Miss iff eps_T > (1+eps_T)/2 "
                "(i.e. eps_T > 1)"
            ),
            (
                "'checkmark' = not returned (a corner counts as success) instead of outcome exit"
            ),
        ),
        method=(
            "endblock-z3: for each eps_T reading find models of (condition and not Case 7) and "
            "(Case 7 and not condition); engine cross-check."
        ),
        suspicion=(
            "False, both directions, under every eps_T reading (a, b, c). Soundness: lengths "
            "[11/2], exit right, y0 1/2, slope 1/2 (top entry, eps_T = 1/4 in a, b and c) "
            "satisfies s <= (1+eps_T)/2 but goes directly to the exit: exit at (19/4,0) after 9 "
            "bounces (Case 9). Completeness: every observed Case 7 violates the condition, e.g. "
            "[5], y0 1/2, slope 9/2 (eps_T = 7/4 (a), 7/36 (b), 11/4 (c)) is Top->Side->Miss, "
            "returned at (0,13/18) after 3 bounces. The appendix variant (eps_T > 1) fails too: "
            "reading a: [3], y0 2/3, slope 2 has eps_T = 4/3 > 1 but exits directly at (8/3,0) "
            "after 1 bounce; reading c: [2], y0 2/3, slope 2 has eps_T = 5/3 > 1 but is "
            "Top->Side->Exit (exit at (4/3,0)). Repaired: Case 7 <=> top entry and s > 2+eps_T "
            "(reading a), i.e. eps_T^(c) > 2; s = 2+eps_T is the corner (l0,0)."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case8",
        kind="table-row",
        title=(
            "Case 8: Top->Side, exit"
        ),
        statement=(
            "8 & Top$\\to$Side & \\checkmark & $t > (1{+}\\epsilon_T)/2$ [columns: Case & "
            "Sequence & Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Top entry and s > (1+eps_T)/2 ==> Top->Side->Exit: side bounce at "
            "height 1 - (1+eps_T)/s, then the robot crosses the exit at u = 2+eps_T-s. Formula: "
            "s <= eps_B < 2s and s > (1+eps_T)/2 => seq = Top>Side>Exit (and outcome exit)."
        ),
        readings=(
            (
                "eps_T = Rem(l0 - (1-y0)s, 2s) (distance from the last top contact to x=l0, as "
                "in Fig. bounce); top entry s <= eps_B < 2s, i.e. eps_T in [0,s); SPEC corners"
            ),
            (
                "one-argument Rem read as a fractional part: eps_T = frac((l0-(1-y0)s)/(2s)) in "
                "[0,1)"
            ),
            (
                "appendix: eps_T = signed u-coordinate of the next virtual bottom contact after "
                "the top bounce = s - Rem(l0-(1-y0)s, 2s)"
            ),
            (
                "appendix conditions instead of the table: Top->Side->Exit iff 0 < eps_T <= "
                "(1+eps_T)/2 (i.e. 0 < eps_T <= 1); Top->Side->Miss iff eps_T > (1+eps_T)/2 "
                "(i.e. eps_T > 1)"
            ),
            (
                "'checkmark' = not returned (a corner counts as success) instead of outcome exit"
            ),
        ),
        method=(
            "endblock-z3: for each eps_T reading find models of (condition and not Case 8); "
            "engine cross-check."
        ),
        suspicion=(
            "False. Condition holds but the robot misses: [5], exit right, y0 1/2, slope 9/2 "
            "(all readings) -> Top->Side->Miss, returned at (0,13/18) after 3 bounces. Condition "
            "holds but no side bounce: [5], y0 1/2, slope 3 (eps_T = 5/2) -> direct exit at "
            "(9/2,0) after 1 bounce (Case 9). Condition holds but corner: SPEC worked case [5], "
            "y0 1/3, slope 3 -> corner (5,0) after 1 bounce (s = 1+eps_T, eps_T = 2) and [11/2], "
            "y0 1/2, slope 1 -> corner (11/2,0) (eps_T = 0). The converse holds (Case 8 needs s "
            "> 1+eps_T). Appendix variant '0 < eps_T <= (1+eps_T)/2' (i.e. eps_T <= 1) also "
            "false: [2], y0 1/2, slope 1 (eps_T = 1/2) is Top->Exit, no side bounce. Repaired: "
            "Case 8 <=> top entry and 1+eps_T < s < 2+eps_T (reading a) <=> 1 < eps_T^(c) < 2."
        ),
    ),
    Statement(
        id="tab:robot_cases_final#case9",
        kind="table-row",
        title=(
            "Case 9: Top->(direct), exit"
        ),
        statement=(
            "9 & Top$\\to$(direct) & \\checkmark & Depends on $x$-position and exit [columns: "
            "Case & Sequence & Exit? & Condition ($t = \\tan\\alpha$)]"
        ),
        formalization=(
            EB_NOTATION + "Top entry and no side bounce: the robot crosses the exit directly "
            "at u = s - eps_T in (0,1); true condition s < 1+eps_T. Appendix: with the last top "
            "bounce P = (P_x,1), P_x = l0 - eps_T, alpha_min = arctan(-1/(L-E-P_x)) and "
            "alpha_max = arctan(-1/(L-P_x)). Formula (SPEC): Case 9 <=> s <= eps_B < 2s and "
            "L-1-P_x < s < L-P_x."
        ),
        readings=(
            (
                "precondition = bottom entry 0 < eps_B < s, SPEC corner rule (touching "
                "(l0,0),(L,0),(L,1) stops the robot), 'x' = leaves the EB leftwards"
            ),
            (
                "row as stated ('Depends on x-position and exit'): only 'Case 9 => exit' is "
                "checkable"
            ),
            (
                "appendix formula literally (E = exit width = 1): tan(alpha) in (-1/(L-1-P_x), "
                "-1/(L-P_x))"
            ),
            (
                "appendix with tan/cot and sign repaired: alpha in (arctan(L-1-P_x), "
                "arctan(L-P_x)), i.e. s in (L-1-P_x, L-P_x)"
            ),
        ),
        method=(
            "endblock-z3: prove Case 9 => exit and Case 9 <=> s < 1+eps_T; evaluate the appendix "
            "alpha_min on an engine example."
        ),
        suspicion=(
            "Exit part true (a direct crossing at 0 < s-eps_T < 1 never touches a corner); the "
            "condition is vague. The appendix formula is false literally: arctan of a negative "
            "number gives a negative angle, e.g. [2], exit right, y0 1/2, slope 1 (P = (1/2,1), "
            "Case 9, exit at (3/2,0) after 1 bounce) gives alpha_min = arctan(-2) < 0 although "
            "alpha = pi/4; E is never defined. Repaired: Case 9 <=> top entry and s < 1+eps_T, "
            "i.e. s in (L-1-P_x, L-P_x)."
        ),
    ),
    Statement(
        id="lemma:first_collision",
        kind="lemma",
        title=(
            "First Bounce"
        ),
        statement=(
            "The first bounce is on the top wall iff $\\tan\\alpha \\le 1 + \\epsilon_B$; on the "
            "right side wall iff $\\tan\\alpha > 1 + \\epsilon_B$."
        ),
        formalization=(
            EB_NOTATION + "Claim (bottom entry, as in the proof 'starting from x = -eps_B'): "
            "the first EB wall contact is the top wall (at u = s - eps_B) iff s <= 1+eps_B, and "
            "the side wall u = 1 (at height (1+eps_B)/s) iff s > 1+eps_B. Formula: 0<eps_B<s => "
            "(first = top <=> s <= 1+eps_B) and (first = side <=> s > 1+eps_B)."
        ),
        readings=(
            (
                "with the bottom-entry precondition 0 < eps_B < s, SPEC corners"
            ),
            (
                "without precondition (any entry)"
            ),
            (
                "corners ignored: the contact at (L,1) counted as a top bounce"
            ),
        ),
        method=(
            "endblock-z3: find a model with s = 1+eps_B (corner (L,1)); prove the strict version."
        ),
        suspicion=(
            "False at the boundary under SPEC: s = 1+eps_B hits the corner (L,1), neither top "
            "nor side: SPEC worked case [5], exit right, y0 1/2, slope 2 (eps_B = 1) -> corner "
            "(5,1) after 2 bounces; eps_B = 0 is a corner at entry ([5], y0 1/2, slope 8/19). "
            "Without the bottom-entry precondition also false: top entry [2], y0 1/2, slope 1 "
            "(eps_B = 3/2) has s <= 1+eps_B but no top bounce in the EB (direct exit at "
            "(3/2,0)). Repaired: for 0<eps_B<s, top iff s < 1+eps_B, side iff s > 1+eps_B, "
            "corner (L,1) iff s = 1+eps_B."
        ),
    ),
    Statement(
        id="lemma:top_sequences",
        kind="lemma",
        title=(
            "Top-First Sequences"
        ),
        statement=(
            "If the first bounce is on the top wall, the path exits immediately (Case~1) iff "
            "$2\\tan\\alpha \\le 1 + \\epsilon_B$, and hits the side wall (Cases~2\\,\\&\\,3) "
            "iff $2\\tan\\alpha > 1 + \\epsilon_B$."
        ),
        formalization=(
            EB_NOTATION + "Claim: bottom entry with first EB bounce on the top wall (s < "
            "1+eps_B): the robot crosses the exit right after (Case 1, at u = 2s - eps_B) iff 2s "
            "<= 1+eps_B, and hits the side wall (Cases 2/3) iff 2s > 1+eps_B. Formula: "
            "0<eps_B<s<1+eps_B => (Case 1 <=> 2s <= 1+eps_B) and (next = side <=> 2s > 1+eps_B)."
        ),
        readings=(
            (
                "bottom entry, SPEC corners"
            ),
            (
                "corners ignored: landing exactly at (L,0) counted as exit"
            ),
        ),
        method=(
            "endblock-z3: model with 2s = 1+eps_B gives the corner (L,0); prove the strict "
            "version."
        ),
        suspicion=(
            "False at 2s = 1+eps_B: the robot lands on the corner (L,0): [5], exit right, y0 "
            "1/2, slope 2/3 (eps_B = 1/3) -> corner (5,0) after 7 bounces. The proof even writes "
            "'exits (0 < x_land <= 1)' although x_land = 1 is that corner. Repaired: Case 1 iff "
            "2s < 1+eps_B, side iff 2s > 1+eps_B, corner iff equal."
        ),
    ),
    Statement(
        id="lem:periodic",
        kind="lemma",
        title=(
            "Periodic Case"
        ),
        statement=(
            "The sequence of $x$-coordinates at which the ray contacts the bottom boundary is "
            "periodic iff $H\\cot\\alpha / L \\in \\mathbb{Q}$. Equivalently, there exist "
            "coprime $p,q > 0$ with $\\tan\\alpha = (H/L)(q/p)$."
        ),
        formalization=(
            "Setting: closed rectangle [0,L]x[0,H] (all sides walls), ray from (0,y0) with "
            "horizontal travel tan(alpha) per unit height. Claim: the sequence of bottom-contact "
            "x-coordinates is periodic iff H cot(alpha)/L in Q iff tan(alpha) = (H/L)(q/p), p,q "
            "coprime. In the paper's own convention the bottom-to-bottom step is 2H tan(alpha), "
            "so the true criterion is H tan(alpha)/L in Q. Under SPEC (H = 1, L rational, s = "
            "tan alpha) both criteria reduce to s in Q."
        ),
        readings=(
            (
                "closed billiard rectangle with SPEC data (H=1, L rational): criterion <=> s "
                "rational; tan and cot forms coincide"
            ),
            (
                "paper literal with arbitrary real L: the cot form is the wrong one (true "
                "criterion H tan(alpha)/L in Q)"
            ),
            (
                "applied to the open pipe (entrance and exit open): the contact sequence is "
                "finite, 'periodic' is vacuous"
            ),
            (
                "trajectories through a corner terminate (sequence finite)"
            ),
        ),
        method=(
            "chain-z3: symbolic unfolding: bottom contacts are x0 + 2Hs*n folded mod 2L, "
            "periodic iff Hs/L rational; confirm with an exact closed-rectangle simulation (L=3, "
            "s=1/2: period 6)."
        ),
        suspicion=(
            "True with caveats. Under SPEC (H = 1, rational L) both forms say 's rational' and "
            "the lemma holds for the closed rectangle (rotation by 2s on a circle of length 2L). "
            "Outside SPEC the cot form is wrong: L = 2^(1/4), tan(alpha) = L gives step 2L, "
            "period 1, yet H cot(alpha)/L = 1/sqrt2 is irrational. The two forms inside the "
            "lemma agree with each other. For the open pipe of the paper the statement is "
            "vacuous."
        ),
    ),
    Statement(
        id="sec:rect/remark",
        kind="remark",
        title=(
            "Period exactly b (rational slope)"
        ),
        statement=(
            "When the slope is rational with $s/(2L) = a/b$ in lowest terms (where $s = "
            "2H\\cot\\alpha$), the trajectory has period exactly~$b$; exit through an opening of "
            "positive length is decidable by checking whether any of the $b$ bounce positions "
            "lies in the exit interval."
        ),
        formalization=(
            "Setting: closed rectangle [0,L]x[0,H]. Here the paper's symbol s is NOT SPEC's "
            "slope: sigma := 2H cot(alpha). Claim: sigma/(2L) = a/b in lowest terms => the "
            "bottom-contact sequence has minimal period exactly b, and exit through an opening "
            "is decided by the b positions. Correct step in the paper's own convention: 2H "
            "tan(alpha) = 2Hs."
        ),
        readings=(
            (
                "literal: sigma = 2H cot(alpha)"
            ),
            (
                "corrected: sigma = 2H tan(alpha) = 2Hs (SPEC slope s)"
            ),
            (
                "period of the folded x-sequence vs period of the full state (position, "
                "direction)"
            ),
        ),
        method=(
            "chain-z3: exact closed-rectangle computation of the bottom-contact sequence for "
            "small rational L, s and compare with b from both readings."
        ),
        suspicion=(
            "False as written (tan/cot). Closed rectangle L = 3, H = 1, tan(alpha) = 1/2, start "
            "(0,1/2): sigma = 2cot(alpha) = 4, sigma/(2L) = 2/3, so b = 3, but the bottom "
            "contacts are 3/4, 7/4, 11/4, 9/4, 5/4, 1/4, 3/4, ... (period 6). With sigma = 2H "
            "tan(alpha) = 1: 1/6, b = 6, correct. Even then the folded sequence can have a "
            "smaller period (a/b = 1/2 with x0 = L/2 gives period 1), and the procedure applies "
            "to a closed rectangle, not to the open pipe. Also the symbol s clashes with the "
            "slope s = tan(alpha)."
        ),
    ),
    Statement(
        id="rmk:aperiodic_dense",
        kind="remark",
        title=(
            "Aperiodic and dense"
        ),
        statement=(
            "When $H\\cot\\alpha / L \\notin \\mathbb{Q}$, the bounce positions are aperiodic "
            "and dense in $[0,L]$. Consequently, any exit of positive length is eventually "
            "reached."
        ),
        formalization=(
            "Claim 1 (closed rectangle): H cot(alpha)/L not in Q (SPEC: s irrational) => bottom "
            "contacts aperiodic and dense in [0,L]. Claim 2: consequently any exit of positive "
            "length is eventually crossed. In the paper's pipes the entrance is also open, so "
            "claim 2 reads: forall L, y0, s irrational: outcome({lengths:[L], exit:'right'}, y0, "
            "s) = exit."
        ),
        readings=(
            (
                "pipe/chain with an open entrance (SPEC): 'eventually reached' = outcome exit"
            ),
            (
                "'reached' = not returned: still false (the counterexample returns)"
            ),
            (
                "closed rectangle with one hole of positive length: true (Kronecker/Weyl)"
            ),
            (
                "'reached' = leaves through some opening (exit or entrance)"
            ),
        ),
        method=(
            "engine-search: decide [5], exit right, y0 1/2, slope sqrt(6) exactly (algebraic "
            "slope); sweep y0 for slope sqrt(37)."
        ),
        suspicion=(
            "Density is true for the closed rectangle. The 'consequently' is false in the "
            "paper's setting: lengths [5], exit right, y0 1/2, slope sqrt(6) -> returned at (0, "
            "5*sqrt(6)/3 - 7/2) after 5 bounces; with slope sqrt(37) every y0 = k/64 returns "
            "(analytically: eps_B = 4 + y0 s ranges over (4, 4+sqrt37) while exit needs eps_B in "
            "(2s-2, 2s), so no y0 in (0,1) exits)."
        ),
    ),
    Statement(
        id="lemma:shallow",
        kind="lemma",
        title=(
            "Shallow Angle Exit"
        ),
        statement=(
            "If a bouncing robot travels inside a rectangular pipe segment with a relative angle "
            "$\\alpha \\le \\pi/4$, it is guaranteed to reach the exit."
        ),
        formalization=(
            "In words: a segment entered (forward) with relative slope s_i = tan(alpha_i) <= 1 "
            "is left through its exit on that pass. Single pipe: forall L, 0<y0<1, 0<s<=1: "
            "outcome({lengths:[L], exit:'right'}, y0, s) = exit. In a chain: s_i = s (odd i), "
            "1/s (even i); the robot crosses J_i forward (or the terminal exit) without "
            "returning."
        ),
        readings=(
            (
                "SPEC corner rule (outcome must be exit)"
            ),
            (
                "'exits' = not returned (corner also counts): then true, for s <= 1 no EB case "
                "is a miss"
            ),
            (
                "corners ignored (paper's model)"
            ),
            (
                "'rectangular pipe segment' = EB model with side exit (as in Sec. 3)"
            ),
            (
                "segment with an end-face exit (reached trivially, modulo its two corners)"
            ),
        ),
        method=(
            "engine-search: sweep rational s <= 1, y0, L for lengths [L] exit right and search "
            "for corner outcomes; also find s < 1 Case 2 instances refuting the proof."
        ),
        suspicion=(
            "False under SPEC corners. alpha < pi/4: lengths [5], exit right, y0 1/2, slope 2/3 "
            "-> corner (5,0) after 7 bounces; [5], y0 1/2, slope 8/19 -> corner (4,0) after 9 "
            "bounces. alpha = pi/4: [11/2], y0 1/2, slope 1 -> corner (11/2,0). The proof is "
            "wrong too: for s < 1 the robot is not always in Case 1 or 9 ([5], y0 1/4, slope 2/3 "
            "is Case 2, exit at (29/6,0) after 8 bounces), and '2 tan alpha < 2 <= 1+eps_B+1' "
            "does not give 2 tan alpha <= 1+eps_B. It cites [Kundu2022Rectilinear] where "
            "rmk:special_case cites [Kundu2024Escape]. Repaired: for s <= 1 the robot exits "
            "unless eps_B = 0 (corner (l0,0)) or eps_B = 2s-1 (corner (L,0)) (brute force: zero "
            "mismatches for s <= 1); in particular it never returns, so the lemma is true under "
            "the 'not returned' reading."
        ),
    ),
    Statement(
        id="def:chain",
        kind="definition",
        title=(
            "Linear Pipe Chain"
        ),
        statement=(
            "A \\emph{linear pipe chain} of length $k$ is $\\mathcal{P} = R_1 \\cup \\cdots "
            "\\cup R_k$ where each $R_i$ is a rectangle of width $1$ and length $L_i \\ge 2$. "
            "Odd-indexed segments are horizontal and even-indexed segments are vertical. "
            "Adjacent segments share a unit-length \\emph{junction} $J_i$, and the chain has "
            "terminal openings at the free ends of $R_1$ (entrance) and $R_k$ (exit)."
        ),
        formalization=(
            "SPEC: R1 = [0,L1]x[0,1] running east; segments are disjoint rectangles tiling the "
            "pipe; J_i = last unit square of R_i; R_{i+1} is attached to the side of J_i the "
            "turn points to; L_i >= 1 for i<k; odd segments horizontal, even vertical "
            "(automatic); exit = end face of R_k (default) or a side window of its last unit; "
            "the union must be a simple polygon."
        ),
        readings=(
            (
                "SPEC: disjoint segments, J_i part of R_i only, L_i >= 1"
            ),
            (
                "paper: L_i >= 2 and J_i 'shared' by R_i and R_{i+1} (overlapping rectangles)"
            ),
            (
                "terminal exit at the free end (end face) vs a side window as in the EB model "
                "and Figs. chain/pipe"
            ),
        ),
        method=(
            "definition: nothing to check (the solver's geometry implements SPEC's version)."
        ),
        suspicion=(
            "Definition, with contradictions: (1) 'share a unit-length junction' suggests "
            "overlapping rectangles, while SPEC (and Fig. chain's colouring) put J_i in R_i "
            "only; (2) L_i >= 2 vs SPEC's L_i >= 1; (3) 'odd-indexed segments are horizontal' "
            "but Fig. chain draws R1 vertical; (4) 'terminal openings at the free ends' but "
            "Figs. chain and pipe draw both openings as side windows of the end units (as in the "
            "single-pipe EB model)."
        ),
    ),
    Statement(
        id="sec:chains/remark",
        kind="remark",
        title=(
            "L-shaped pipe: exit from R2 guaranteed"
        ),
        statement=(
            "The simplest case $k=2$ is the L-shaped pipe (Figure~\\ref{fig:pipe}): a horizontal "
            "segment $R_1$ joined orthogonally to a vertical segment $R_2$. When the robot "
            "crosses the junction, the wall orientations swap and the relative angle is "
            "complemented (formalised in Observation~\\ref{obs:angle} below). Thus if the robot "
            "exits $R_1$ with angle $\\alpha > \\pi/4$, the relative angle in $R_2$ becomes "
            "$\\pi/2 - \\alpha < \\pi/4$, and by Lemma~\\ref{lemma:shallow} exit from $R_2$ is "
            "guaranteed."
        ),
        formalization=(
            "k = 2, s > 1: if the robot crosses J1's window into R2 (relative slope 1/s < 1 "
            "there), its outcome is exit without coming back. Formula: forall L1, L2, turn, "
            "exit, y0, s>1: crosses(J1, forward) => outcome = exit."
        ),
        readings=(
            (
                "SPEC corner rule"
            ),
            (
                "'exit' = not returned (corner counts): then true"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: sweep [L1,L2] with half-integer lengths, s > 1 rational, all "
            "turns/exits; report corner outcomes after a single forward J1 crossing."
        ),
        suspicion=(
            "False under SPEC: lengths [5, 5/2], turns [right], exit end, y0 1/2, slope 3 -> "
            "crosses J1 once, then corner (4,-5/2) (an endpoint of the exit face) after 8 "
            "bounces. True if corners are ignored: with relative slope < 1 the robot cannot "
            "return from R2."
        ),
    ),
    Statement(
        id="obs:angle",
        kind="observation",
        title=(
            "Angle complement at a junction"
        ),
        statement=(
            "When a bouncing robot moves from $R_i$ to $R_{i+1}$, its \\emph{relative reflection "
            "angle} changes by $\\pi/2$. More precisely, if the robot travels in $R_i$ with "
            "relative angle $\\alpha$ measured with respect to the horizontal walls of $R_i$, "
            "then upon entering $R_{i+1}$ the corresponding relative angle (measured with "
            "respect to the walls of $R_{i+1}$) equals \\[ \\alpha' \\;=\\; "
            "\\frac{\\pi}{2}-\\alpha. \\]"
        ),
        formalization=(
            "In words: reflections only flip signs of (vx,vy), so |vx|,|vy| are invariant; in a "
            "horizontal segment the along/across ratio is |vx|/|vy| = s, in a vertical one "
            "|vy|/|vx| = 1/s. Formula: tan(alpha') = cot(alpha), alpha' = pi/2 - alpha."
        ),
        readings=(
            (
                "alpha measured from the wall normal (SPEC and Sec. 3)"
            ),
            (
                "alpha measured from the horizontal walls (this observation's wording): the "
                "complement relation holds either way"
            ),
        ),
        method=(
            "chain-z3: trivial symbolic check (velocity components invariant up to sign; roles "
            "swap)."
        ),
        suspicion=(
            "True. Note the wording 'measured with respect to the horizontal walls' conflicts "
            "with Sec. 3's 'measured clockwise from the vertical', the root of the tan/cot "
            "confusion in def:transition and lem:periodic."
        ),
    ),
    Statement(
        id="lem:angle_chain",
        kind="lemma",
        title=(
            "Angle Alternation"
        ),
        statement=(
            "Let the robot enter $R_1$ with relative angle $\\alpha \\in (0, \\pi/2)$. The "
            "relative angle in $R_i$ is $\\alpha_i = \\alpha$ if $i$ is odd and $\\alpha_i = "
            "\\pi/2 - \\alpha$ if $i$ is even. In particular, if $\\alpha = \\pi/4$ then "
            "$\\alpha_i = \\pi/4$ for all~$i$."
        ),
        formalization=(
            "Relative slope in R_i: s_i = s for odd i, 1/s for even i (alpha_i = alpha, pi/2 - "
            "alpha); s = 1 => s_i = 1 for all i."
        ),
        readings=(
            (
                "SPEC relative slope (1/s in vertical segments)"
            ),
        ),
        method=(
            "chain-z3: induction over turns: direction stays (+-s, +-1); horizontal segments are "
            "the odd ones."
        ),
        suspicion=(
            "True (under SPEC by construction: R1 horizontal, turns alternate orientation)."
        ),
    ),
    Statement(
        id="def:transition",
        kind="definition",
        title=(
            "Segment Transition Map"
        ),
        statement=(
            "For segment $R_i$ with length $L_i$ and relative angle $\\alpha_i$, define $T_i : "
            "[0,1] \\to [0,1]$ by $T_i(y_i) = 1 - | ((y_i + L_i \\tan\\alpha_i) \\bmod 2) - 1 "
            "|$, provided the robot exits $R_i$ through junction~$J_i$."
        ),
        formalization=(
            "T_i(y) = 1 - |((y + L_i tan(alpha_i)) mod 2) - 1| = fold(y + L_i s_i), fold(v) = "
            "distance from v to the nearest even integer (a tent map). Intended meaning: the "
            "transverse entry coordinate in R_{i+1}."
        ),
        readings=(
            (
                "literal: displacement L_i tan(alpha_i) = L_i s_i"
            ),
            (
                "cot reading: the transverse displacement over an along-distance L_i is L_i / "
                "s_i (correct under SPEC)"
            ),
            (
                "L_i the full length vs L_i - 1 (junction excluded)"
            ),
        ),
        method=(
            "definition: nothing to check by itself; thm:propagation tests the asserted meaning."
        ),
        suspicion=(
            "Definition, but ill-posed: it uses tan where the transverse displacement is L "
            "cot(alpha) = L/s in the paper's own convention; it evaluates the height at the far "
            "end face x = L_i (a wall under SPEC) instead of at the junction window (a side "
            "window of J_i); and it drops the heading, so the next segment's entry is not a "
            "function of y alone."
        ),
    ),
    Statement(
        id="thm:propagation",
        kind="theorem",
        title=(
            "Entry Point Propagation"
        ),
        statement=(
            "If the robot exits $R_i$ through $J_i$, the entry position into $R_{i+1}$ is "
            "$y_{i+1} = T_i(y_i)$."
        ),
        formalization=(
            "If the robot crosses J_i's window forward at point X, its transverse coordinate in "
            "R_{i+1} (distance from R_{i+1}'s right-hand wall, or from the other wall) equals "
            "T_i(y_i). Formula: crosses(J_i, X, forward) => y_{i+1}(X) = T_i(y_i) (or 1 - "
            "T_i(y_i))."
        ),
        readings=(
            (
                "T with tan, length L_i"
            ),
            (
                "T with cot (L_i/s_i), length L_i"
            ),
            (
                "tan or cot with length L_i - 1"
            ),
            (
                "y_{i+1} measured from the left-hand wall (1 - y)"
            ),
        ),
        method=(
            "engine-search: for chains [L1, L2] compute the exact J1 crossing and compare with "
            "T_1 under all readings."
        ),
        suspicion=(
            "False under every reading: lengths [3,3], turns [right], exit end, y0 1/2, slope "
            "1/2: the robot crosses J1's window at (11/4, 0), so y_2 = 3/4 (1/4 from the other "
            "wall), but T_1(1/2) = fold(1/2 + 3/2) = 0 (tan), fold(1/2 + 6) = 1/2 (cot), "
            "fold(1/2+1) = 1/2 and fold(1/2+4) = 1/2 (L_i - 1); the run ends exit at (9/4,-3) "
            "after 7 bounces. 593 cases of a small grid contradict all readings. The proof "
            "evaluates the unfolded height at x = L_i, but the window is J_i's side, crossed at "
            "u in (0,1) which depends on the EB case. Repaired: the crossing abscissa (in R_i's "
            "frame, mirrored for left turns) is u = 2s-eps_B (Case 1), 2+eps_B-2s (Case 2), "
            "s-eps_T (Case 9), 2+eps_T-s (Case 8); y_{i+1} is u measured from the inner "
            "(reflex-corner) wall of R_{i+1}, and the heading must be carried along."
        ),
    ),
    Statement(
        id="def:chain-transition",
        kind="definition",
        title=(
            "Chain Transition Map"
        ),
        statement=(
            "The \\emph{chain transition map} from the entrance of $R_1$ to the entrance of "
            "$R_{j+1}$ is the composition \\[ \\Phi_j = T_j \\circ T_{j-1} \\circ \\cdots \\circ "
            "T_1. \\] Thus $y_{j+1} = \\Phi_j(y_0)$, provided the robot successfully exits each "
            "intermediate segment."
        ),
        formalization=(
            "Phi_j = T_j o ... o T_1 and the asserted identity y_{j+1} = Phi_j(y0) whenever the "
            "robot leaves each of R_1..R_j forward."
        ),
        readings=(
            (
                "identity with the paper's T_i (tan)"
            ),
            (
                "identity with the cot reading"
            ),
            (
                "composition only (pure definition)"
            ),
        ),
        method=(
            "engine-search: same chains as thm:propagation; compare the true entry coordinate "
            "into R_{j+1} with Phi_j(y0)."
        ),
        suspicion=(
            "The composition is a definition; the asserted identity is false (inherits "
            "thm:propagation): [3,3], right, end, y0 1/2, slope 1/2 gives y_2 = 3/4 but "
            "Phi_1(1/2) in {0, 1/2}. Even with the true crossing maps, a composition on y alone "
            "is not well defined (the heading is missing)."
        ),
    ),
    Statement(
        id="rem:structure",
        kind="remark",
        title=(
            "Structure of T_i"
        ),
        statement=(
            "Each map $T_i$ is piecewise linear on $[0,1]$. The parameter $\\delta_i = L_i "
            "\\tan\\alpha_i \\bmod 2$ determines the translation amount. When $\\delta_i$ is "
            "irrational, iteration of the underlying circle rotation produces an equidistributed "
            "sequence by Weyl's theorem. When $\\delta_i$ is rational, the orbit is periodic."
        ),
        formalization=(
            "(1) T_i is piecewise linear on [0,1]; (2) delta_i = L_i tan(alpha_i) mod 2 is the "
            "translation; (3) delta_i irrational => iterates of the underlying rotation y -> y + "
            "delta_i (mod 2) are equidistributed (Weyl); (4) delta_i rational => periodic orbit."
        ),
        readings=(
            (
                "iteration of the rotation R(y) = y + delta mod 2 on R/2Z"
            ),
            (
                "iteration of T_i itself (the folded map)"
            ),
            (
                "delta with cot (L_i/s_i) instead of tan"
            ),
        ),
        method=(
            "chain-z3: exact arithmetic in Q(sqrt2): iterate T(y) = 1-|((y+delta) mod 2)-1| with "
            "delta = sqrt2 - 1 from y = 9/10."
        ),
        suspicion=(
            "Parts (1), (3) for the rotation, and (4) are true but irrelevant: the robot never "
            "iterates one T_i, and T_i is not the real crossing map. Read as iteration of T_i it "
            "is false: with delta = sqrt2 - 1, T(9/10) = 21/10 - sqrt2 and T(T(9/10)) = 9/10, "
            "period 2 despite irrational delta (every y in (1-delta,1] has period <= 2 since "
            "T(y) = 2-delta-y there). Under SPEC delta should be L_i/s_i."
        ),
    ),
    Statement(
        id="thm:pi4_chain",
        kind="theorem",
        title=(
            "Exit for alpha = pi/4"
        ),
        statement=(
            "A bouncing robot with initial angle $\\alpha = \\pi/4$ exits every segment of a "
            "linear pipe chain on its first pass."
        ),
        formalization=(
            "forall valid chains (lengths, turns, exit), forall 0<y0<1: slope 1 => outcome exit "
            "and every junction window is crossed exactly once, forward (no backward crossing)."
        ),
        readings=(
            (
                "SPEC corner rule"
            ),
            (
                "'exits' = not returned (corner counts): then true (no miss at s = 1)"
            ),
            (
                "corners ignored"
            ),
            (
                "'first pass' = no backward junction crossing before the exit"
            ),
        ),
        method=(
            "engine-search: counterexamples with half-integer lengths; engine-exhaustive over "
            "random integer chains (k <= 5) for the repaired statement."
        ),
        suspicion=(
            "False under SPEC: [11/2], exit right, y0 1/2, slope 1 -> corner (11/2,0) after 5 "
            "bounces; with k = 2 and the default end exit: [5, 5/2], turns [right], exit end, y0 "
            "1/2, slope 1 -> corner (4,-5/2) after 8 bounces. True for integer lengths: every "
            "trajectory line is x +- y = c with c = +-y0 (mod 1) while all corners have integer "
            "coordinates, so no corner is touched, and then each EB is Case 2 or Case 9 (2450 "
            "random integer chains: all single pass exits). Repaired: 'if all L_i are integers "
            "(more generally, no corner lies on the trajectory), alpha = pi/4 traverses in a "
            "single pass'."
        ),
    ),
    Statement(
        id="lem:dichotomy",
        kind="lemma",
        title=(
            "Guaranteed vs. Conditional Segments"
        ),
        statement=(
            "Consider a linear pipe chain with initial angle $\\alpha \\in (0, \\pi/2)$, "
            "$\\alpha \\neq \\pi/4$. Segments where the effective relative angle is at most "
            "$\\pi/4$ are \\emph{guaranteed segments}: the robot always exits on its first pass, "
            "regardless of entry position (by Lemma~\\ref{lemma:shallow}). Segments where the "
            "effective relative angle exceeds $\\pi/4$ are \\emph{conditional segments}: whether "
            "the robot exits depends on the entry position $y_i$ and the specific conditions of "
            "Table~\\ref{tab:robot_cases_final}. By Lemma~\\ref{lem:angle_chain}: if $\\alpha < "
            "\\pi/4$, odd-indexed segments are guaranteed and even-indexed segments are "
            "conditional; if $\\alpha > \\pi/4$, even-indexed segments are guaranteed and "
            "odd-indexed segments are conditional."
        ),
        formalization=(
            "(i) s_i <= 1 in R_i => on every forward entry the robot leaves R_i forward, for "
            "every entry position y_i; (ii) s_i > 1 => whether it does depends on y_i (both "
            "outcomes occur); (iii) s < 1 => odd segments have s_i = s < 1 and even ones 1/s > "
            "1; s > 1 => the reverse."
        ),
        readings=(
            (
                "SPEC corner rule"
            ),
            (
                "'exits' = not returned (corner counts): (i) then true"
            ),
            (
                "'conditional' only a label (no existence claim)"
            ),
            (
                "'depends on y_i' as an existence claim (some y_i exit, some miss)"
            ),
        ),
        method=(
            "engine-search: corner counterexamples for (i) in odd and even segments; sweep y0 "
            "for a fixed conditional segment to refute (ii)."
        ),
        suspicion=(
            "(iii) true. (i) false under SPEC corners: [5], exit right, y0 1/2, slope 2/3 -> "
            "corner (5,0) (odd segment, alpha < pi/4); even segment, alpha > pi/4: [5, 5/2], "
            "right, end, y0 1/2, slope 3 -> corner (4,-5/2) after 8 bounces. (ii) false as an "
            "existence claim: for [5], exit right, slope 6 (or sqrt(37)) every y0 returns; and a "
            "last segment with an end exit is always left forward (modulo corners) whatever its "
            "angle."
        ),
    ),
    Statement(
        id="thm:irrational_chain",
        kind="theorem",
        title=(
            "Exiting Irrational Slopes"
        ),
        statement=(
            "Let the robot enter segment $R_i$ with relative angle $\\alpha_i$ such that "
            "$\\frac{\\cot\\alpha_i}{L_i} \\notin \\mathbb{Q}$. Then the sequence of bounce "
            "points on the boundary of $R_i$ is dense, and the robot's trajectory eventually "
            "intersects any exit of positive length."
        ),
        formalization=(
            "cot(alpha_i)/L_i not in Q (SPEC: s irrational, L_i rational) => the bounce points "
            "in R_i are dense and the robot eventually crosses R_i's forward exit (J_i's window, "
            "or the terminal exit for i = k). Single pipe: forall y0: outcome([L], right, y0, s) "
            "= exit."
        ),
        readings=(
            (
                "'exit' = forward exit (junction window or terminal exit)"
            ),
            (
                "'exit' = any opening of R_i, including the way back"
            ),
            (
                "'exit' = not returned: still false (the counterexample returns)"
            ),
            (
                "closed-rectangle reading (ignores that R_i is open at its start)"
            ),
        ),
        method=(
            "engine-search: decide [5], exit right, y0 1/2, slope sqrt(6) with exact algebraic "
            "arithmetic; sweep y0 with slope sqrt(37)."
        ),
        suspicion=(
            "False: lengths [5], exit right, y0 1/2, slope sqrt(6): after 5 bounces the robot "
            "returns through the entrance at (0, 5*sqrt(6)/3 - 7/2); only 5 bounce points, "
            "nothing dense. With slope sqrt(37) on [5] every y0 returns. The proof applies the "
            "closed-rectangle remark to an open segment. True only under the weak reading "
            "'eventually leaves R_i through some opening'."
        ),
    ),
    Statement(
        id="cor:irrational_chain",
        kind="corollary",
        title=(
            "Irrational Chain Exit"
        ),
        statement=(
            "Suppose that for every segment $R_i$ in the chain, $\\frac{\\cot\\alpha_i}{L_i} "
            "\\notin \\mathbb{Q}$. A sufficient condition is $\\tan\\alpha \\notin \\mathbb{Q}$ "
            "with all $L_i$ rational. Then the robot is guaranteed to exit the entire chain, "
            "regardless of initial position~$y_0$."
        ),
        formalization=(
            "s irrational and all L_i rational => forall 0<y0<1: outcome(chain, y0, s) = exit. "
            "(The first hypothesis, cot(alpha_i)/L_i not in Q for all i, is equivalent under "
            "rational L_i.)"
        ),
        readings=(
            (
                "'exit' = terminal exit (SPEC outcome exit)"
            ),
            (
                "'exit' = not returned: still false (the counterexamples return)"
            ),
            (
                "'exit' = leaves the chain through either opening (trivially true)"
            ),
        ),
        method=(
            "engine-search: exact algebraic runs for k = 1 and k = 2 with slope sqrt(6) and "
            "sqrt(37)."
        ),
        suspicion=(
            "False: [5], exit right, y0 1/2, slope sqrt(6) -> returned after 5 bounces; with the "
            "default end exit: [5,3], turns [right], exit end, y0 1/2, slope sqrt(6) -> returned "
            "after 5 bounces (R1 misses its junction window); [5], exit right, slope sqrt(37): "
            "returned for every y0 (proved: the exit window is unreachable). The proof's 'by "
            "density the robot will eventually hit both exits' ignores that reaching the "
            "entrance ends the run."
        ),
    ),
    Statement(
        id="cor:rational_chain",
        kind="corollary",
        title=(
            "Rational Chain Decidability"
        ),
        statement=(
            "For a linear chain where every segment has rational effective slope "
            "$\\frac{\\cot\\alpha_i}{L_i} \\in \\mathbb{Q}$, the question of whether the robot "
            "exits the chain is decidable. In each segment, the trajectory is periodic, so the "
            "set of possible entry points into each segment is finite. Since the chain is finite "
            "and each segment contributes finitely many states, reachability of the terminal "
            "exit is decidable by exhaustive enumeration."
        ),
        formalization=(
            "s rational (all data rational) => the outcome (exit / returned / corner) is "
            "computable: the trajectory from the entrance reaches an opening or a corner after "
            "finitely many bounces (SPEC: trapped is impossible from the entrance for rational "
            "data)."
        ),
        readings=(
            (
                "decidability of the SPEC outcome"
            ),
            (
                "the paper's argument (periodic trajectory in each segment, finitely many entry "
                "points)"
            ),
        ),
        method=(
            "engine-exhaustive: run the engine on a grid of rational chains; every answer must "
            "be a certified exit/returned/corner, never 'undecided'."
        ),
        suspicion=(
            "True (decidable). Rational data put every bounce point on a finite lattice inside "
            "the bounded pipe, so the state set is finite; the dynamics is invertible, so a "
            "trajectory from the entrance cannot cycle and must end at an opening or a corner. "
            "Caveat: the paper's justification ('the trajectory is periodic in each segment') is "
            "wrong for open segments; finiteness comes from the lattice argument."
        ),
    ),
    Statement(
        id="def:single_pass",
        kind="definition",
        title=(
            "Single-Pass Traversal"
        ),
        statement=(
            "A robot \\emph{traverses the chain in a single pass} if, starting from the entrance "
            "of $R_1$, it sequentially exits $R_1$ through $J_1$, then $R_2$ through $J_2$, and "
            "so on, reaching the terminal exit at $R_k$ without ever re-entering a previously "
            "visited segment."
        ),
        formalization=(
            "Under SPEC: single pass <=> the junction windows J_1..J_{k-1} are each crossed "
            "exactly once, all forward, and the outcome is exit."
        ),
        readings=(
            (
                "SPEC: J_i is part of R_i, 'exits R_i through J_i' = crosses J_i's side window"
            ),
        ),
        method=(
            "definition: nothing to check."
        ),
        suspicion=(
            "Definition. 'Exits R_1 through J_1' conflicts with SPEC, where J_1 is part of R_1 "
            "and the way out is J_1's side window."
        ),
    ),
    Statement(
        id="thm:single_pass",
        kind="theorem",
        title=(
            "Single-Pass Sufficient Conditions"
        ),
        statement=(
            "The robot traverses the chain in a single pass if, for every segment $R_i$, the "
            "entry position $y_i$ and relative angle $\\alpha_i$ satisfy an exit condition from "
            "Table~\\ref{tab:robot_cases_final}. Concretely, single-pass traversal holds if: "
            "\\begin{enumerate} \\item $\\alpha_i \\leq \\pi/4$ for all $i$ (i.e., $\\alpha = "
            "\\pi/4$), or \\item for each conditional segment $R_i$ (where $\\alpha_i > "
            "\\pi/4$), one of Cases~1, 2, 8, or~9 of Table~\\ref{tab:robot_cases_final} holds, "
            "i.e., the End Block analysis yields an exit rather than a miss. \\end{enumerate} "
            "The entry position $y_i$ is computed iteratively as $y_i = T_{i-1}(y_{i-1})$ via "
            "Theorem~\\ref{thm:propagation}."
        ),
        formalization=(
            "If for every segment either s_i <= 1 (guaranteed) or an exit condition of Case 1, "
            "2, 8 or 9 holds at (y_i, s_i) with y_i = T_{i-1}(y_{i-1}), then the robot traverses "
            "the chain in a single pass (outcome exit, only forward junction crossings)."
        ),
        readings=(
            (
                "condition = the table's inequality conditions with the paper's T_i"
            ),
            (
                "condition = the actual EB pattern in R_i is 1, 2, 8 or 9"
            ),
            (
                "item 1 literally 'alpha_i <= pi/4 for all i', i.e. alpha = pi/4"
            ),
        ),
        method=(
            "engine-search: k = 1 chains satisfying the table conditions but missing; guaranteed "
            "segments hitting corners."
        ),
        suspicion=(
            "False. Table-condition reading: [3], exit right, y0 1/2, slope 3 (k = 1, "
            "conditional) satisfies Case 8's condition (eps_T = 1/2, 3 > 3/4) yet returns at "
            "(0,1/2) after 3 bounces; [5], y0 1/2, slope 2 satisfies Case 2's and hits the "
            "corner (5,1). Actual-pattern reading: guaranteed segments can hit corners: k = 1, "
            "[5], right, y0 1/2, slope 2/3 -> corner (5,0). Item 1: [11/2], right, y0 1/2, slope "
            "1 -> corner (11/2,0). The proof's induction also relies on the false propagation "
            "map."
        ),
    ),
    Statement(
        id="def:return",
        kind="definition",
        title=(
            "Return Map"
        ),
        statement=(
            "If the robot enters $R_i$ at transverse position $y_i$ but misses the End Block "
            "exit, it returns through $J_{i-1}$ at some position $y_i^{\\mathrm{ret}}$. Define "
            "the \\emph{return map} $\\overline{T}_i : [0,1] \\to [0,1]$ by "
            "$\\overline{T}_i(y_i) = y_i^{\\mathrm{ret}}$."
        ),
        formalization=(
            "If the robot enters R_i at y_i and misses the EB exit, it crosses back through "
            "J_{i-1} (or R_1's entrance for i = 1) at y_i^ret; Tbar_i(y_i) := y_i^ret."
        ),
        readings=(
            (
                "SPEC: return point measured in R_{i-1}'s frame"
            ),
            (
                "function of y_i alone (as written)"
            ),
        ),
        method=(
            "definition: nothing to check; the implicit claims are tested with thm:composite."
        ),
        suspicion=(
            "Definition with implicit claims: after a miss the robot does return through J_{i-1} "
            "unless it touches a corner (e.g. [2], exit right, y0 1/7, slope 14/3 -> corner "
            "(0,1)); and the return point is not a function of y_i alone (it also depends on the "
            "heading; see thm:composite)."
        ),
    ),
    Statement(
        id="def:global_state",
        kind="definition",
        title=(
            "Global State"
        ),
        statement=(
            "The \\emph{global state} of the robot at any junction $J_i$ is the triple $(i, y, "
            "d)$, where $i$ is the junction index, $y \\in [0,1]$ is the transverse position, "
            "and $d \\in \\{+, -\\}$ indicates the direction of travel ($+$ for forward, $-$ for "
            "backward in the chain)."
        ),
        formalization=(
            "State at a junction crossing: (i, y, d), i the junction index, y the transverse "
            "position, d in {+,-} the direction along the chain."
        ),
        readings=(
            (
                "as written (no heading component)"
            ),
        ),
        method=(
            "definition: nothing to check."
        ),
        suspicion=(
            "Definition, incomplete: it omits the transverse heading (the sign of the velocity "
            "along the window) and the terminal states (returned / exit / corner), which makes "
            "thm:composite false."
        ),
    ),
    Statement(
        id="thm:composite",
        kind="theorem",
        title=(
            "Composite Dynamical System"
        ),
        statement=(
            "The robot's motion through the chain defines a dynamical system on the state space "
            "$\\mathcal{S} = \\{1, \\ldots, k-1\\} \\times [0,1] \\times \\{+,-\\}$. The "
            "dynamics are: \\begin{enumerate} \\item If the robot is at $J_i$ traveling forward "
            "($d=+$), it enters $R_{i+1}$. If it exits $R_{i+1}$ forward through $J_{i+1}$, the "
            "new state is $(i{+}1, T_{i+1}(y), +)$; if it misses and returns through $J_i$, the "
            "new state is $(i, \\overline{T}_{i+1}(y), -)$. \\item If the robot is at $J_i$ "
            "traveling backward ($d=-$), it re-enters $R_i$. If it exits $R_i$ backward through "
            "$J_{i-1}$, the new state is $(i{-}1, \\overline{T}_i(y), -)$; if it exits forward "
            "through $J_i$, the new state is $(i, T_i(y), +)$. \\end{enumerate}"
        ),
        formalization=(
            "There are maps T_i, Tbar_i : [0,1] -> [0,1] such that every trajectory's "
            "consecutive junction crossings (i,y,d) -> (i',y',d') follow rules 1-2. Formula: "
            "forall trajectories A, B of the same chain and slope: state_A(n) = state_B(m) = "
            "(i,y,d) => next_A = next_B."
        ),
        readings=(
            (
                "state = (i, y, d) as defined (no heading)"
            ),
            (
                "state extended with the heading sign and terminal states (then trivially true "
                "by determinism)"
            ),
            (
                "T_i as the paper's formula vs the true crossing map"
            ),
        ),
        method=(
            "engine-search: for fixed chain and slope, sweep y0 and group trajectories by their "
            "first J1 crossing point; report groups with different successors."
        ),
        suspicion=(
            "False as stated: the successor is not a function of (i,y,d). Lengths [5,5], turns "
            "[right], exit left, slope 2/3: y0 = 1/4 and y0 = 3/4 both cross J1 forward at "
            "(29/6, 0) (state (1, 5/6, +)), but y0 = 1/4 exits at (5,-17/4) after 12 bounces "
            "while y0 = 3/4 comes back into R1 and returns at (0,3/4) after 21 bounces (they "
            "cross J1 with opposite tangential velocity). Rule 2 applies T_i, defined for a pass "
            "from R_i's start, to a re-entry from J_i, and corners are not modelled. Repaired: "
            "state (i, y, d, h) with heading h and maps from the EB analysis."
        ),
    ),
    Statement(
        id="thm:eventual",
        kind="theorem",
        title=(
            "Exit for Dense Trajectories"
        ),
        statement=(
            "Let $\\alpha$ be such that $\\tan\\alpha \\notin \\mathbb{Q}$ and all segment "
            "lengths $L_i$ are rational. Then the robot eventually exits the chain through the "
            "terminal exit at~$R_k$."
        ),
        formalization=(
            "s irrational, all L_i rational => outcome exit (the robot eventually leaves through "
            "R_k's terminal exit), for every 0<y0<1."
        ),
        readings=(
            (
                "'exits through the terminal exit' = SPEC outcome exit"
            ),
            (
                "'exits' = not returned: still false (the counterexamples return)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "the proof's sub-claim: the set of entry positions of a conditional segment that "
                "exit forward is a non-degenerate interval"
            ),
        ),
        method=(
            "engine-search: exact algebraic runs ([5] and [5,3]) with slopes sqrt(6), sqrt(37)."
        ),
        suspicion=(
            "False: [5], exit right, y0 1/2, slope sqrt(6) -> returned at (0, 5*sqrt(6)/3 - 7/2) "
            "after 5 bounces; [5,3], right, end, same start -> returned after 5 bounces. With "
            "slope sqrt(37) on [5], exit right, no y0 exits at all, refuting the proof's "
            "'non-degenerate exit interval'. The proof's 'entry positions are dense by Weyl' is "
            "false: in R1 the robot makes one pass and leaves through the entrance. Only the "
            "weak reading 'leaves through some opening' survives."
        ),
    ),
    Statement(
        id="tab:chain_summary#row1",
        kind="table-row",
        title=(
            "alpha = pi/4: always exits (single pass)"
        ),
        statement=(
            "$\\alpha = \\pi/4$ & Always exits (single pass) & Thm~\\ref{thm:pi4_chain} "
            "[columns: Condition on $\\alpha$ & Guarantee & Ref.]"
        ),
        formalization=(
            "s = 1 => forall valid chains, forall y0: outcome exit with only forward junction "
            "crossings (= thm:pi4_chain)."
        ),
        readings=(
            (
                "SPEC corner rule, 'exits' = outcome exit"
            ),
            (
                "'exits' = not returned (corner counts as success)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: half-integer chains at slope 1."
        ),
        suspicion=(
            "False under SPEC: [11/2], exit right, y0 1/2, slope 1 -> corner (11/2,0) after 5 "
            "bounces; [5, 5/2], right, end, y0 1/2, slope 1 -> corner (4,-5/2) after 8 bounces. "
            "True for integer lengths (see thm:pi4_chain) and under the 'not returned' reading."
        ),
    ),
    Statement(
        id="tab:chain_summary#row2",
        kind="table-row",
        title=(
            "alpha < pi/4: odd guaranteed, even conditional"
        ),
        statement=(
            "$\\alpha < \\pi/4$ & Odd guaranteed; even conditional & Lem~\\ref{lem:dichotomy} "
            "[columns: Condition on $\\alpha$ & Guarantee & Ref.]"
        ),
        formalization=(
            "s < 1 => odd segments (s_i = s < 1) always left forward on each forward entry; even "
            "segments (s_i = 1/s > 1) conditional (= lem:dichotomy)."
        ),
        readings=(
            (
                "SPEC corner rule, 'exits' = outcome exit"
            ),
            (
                "'exits' = not returned (corner counts as success)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: corner outcomes in odd segments with s < 1."
        ),
        suspicion=(
            "Parity part true; 'guaranteed' false under SPEC corners: [5], exit right, y0 1/2, "
            "slope 2/3 -> corner (5,0) after 7 bounces; [5], y0 1/2, slope 8/19 -> corner (4,0). "
            "True under the 'not returned' reading."
        ),
    ),
    Statement(
        id="tab:chain_summary#row3",
        kind="table-row",
        title=(
            "alpha > pi/4: even guaranteed, odd conditional"
        ),
        statement=(
            "$\\alpha > \\pi/4$ & Even guaranteed; odd conditional & Lem~\\ref{lem:dichotomy} "
            "[columns: Condition on $\\alpha$ & Guarantee & Ref.]"
        ),
        formalization=(
            "s > 1 => even segments (s_i = 1/s < 1) always left forward on each forward entry; "
            "odd segments conditional (= lem:dichotomy)."
        ),
        readings=(
            (
                "SPEC corner rule, 'exits' = outcome exit"
            ),
            (
                "'exits' = not returned (corner counts as success)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: k = 2 chains, s > 1, corner outcome inside R2 after one forward J1 "
            "crossing."
        ),
        suspicion=(
            "Parity part true; 'guaranteed' false under SPEC corners: [5, 5/2], turns [right], "
            "exit end, y0 1/2, slope 3 -> corner (4,-5/2) after 8 bounces (in R2, on the first "
            "pass). True under the 'not returned' reading."
        ),
    ),
    Statement(
        id="tab:chain_summary#row4",
        kind="table-row",
        title=(
            "Irrational slope, L_i in Q: always exits (multi-pass)"
        ),
        statement=(
            "Irrational slope, $L_i \\in \\mathbb{Q}$ & Always exits (multi-pass) & "
            "Thm~\\ref{thm:irrational_chain} [columns: Condition on $\\alpha$ & Guarantee & Ref.]"
        ),
        formalization=(
            "s irrational, L_i rational => forall y0: outcome exit (= thm:eventual / "
            "cor:irrational_chain; the table cites thm:irrational_chain)."
        ),
        readings=(
            (
                "SPEC corner rule, 'exits' = outcome exit"
            ),
            (
                "'exits' = not returned (corner counts as success)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: exact algebraic runs with slopes sqrt(6), sqrt(37)."
        ),
        suspicion=(
            "False: [5], exit right, y0 1/2, slope sqrt(6) -> returned at (0, 5*sqrt(6)/3 - 7/2) "
            "after 5 bounces; [5,3], right, end, same -> returned. The Ref column points to "
            "thm:irrational_chain although the multi-pass claim is thm:eventual."
        ),
    ),
    Statement(
        id="tab:chain_summary#row5",
        kind="table-row",
        title=(
            "Rational slope: decidable in finite time"
        ),
        statement=(
            "Rational slope & Decidable in finite time & Cor~\\ref{cor:rational_chain} [columns: "
            "Condition on $\\alpha$ & Guarantee & Ref.]"
        ),
        formalization=(
            "s rational (all data rational) => outcome computable in finite time (= "
            "cor:rational_chain)."
        ),
        readings=(
            (
                "SPEC corner rule, 'exits' = outcome exit"
            ),
            (
                "'exits' = not returned (corner counts as success)"
            ),
            (
                "'exits' = leaves through some opening"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-exhaustive: the engine returns a certified outcome on a rational grid, never "
            "'undecided'."
        ),
        suspicion=(
            "True (finite lattice of states + invertibility; see cor:rational_chain)."
        ),
    ),
    Statement(
        id="sec:circular/theorem",
        kind="theorem",
        title=(
            "Circular joints guarantee exit"
        ),
        statement=(
            "If the pipes are connected with circular joints, a robot entering the pipe system "
            "will definitely exit."
        ),
        formalization=(
            "Outside SPEC's model (SPEC has only orthogonal junction squares). Intended: "
            "straight width-1 pipes joined by concentric quarter-annulus joints; every "
            "trajectory from the entrance reaches the terminal exit. Formula: forall y0, s: "
            "outcome = exit."
        ),
        readings=(
            (
                "terminal exit = end face of the last straight pipe"
            ),
            (
                "terminal exit = side window of the last unit with a closed end face (EB model)"
            ),
            (
                "'exit' = leaves through either opening"
            ),
        ),
        method=(
            "definition: outside SPEC (no circular joints in the engine); checked by argument "
            "only (angular momentum about the joint centre)."
        ),
        suspicion=(
            "Conclusion true with caveats, proof wrong. Specular reflection makes equal angles "
            "with the tangent, so 'the reflected ray makes a strictly larger angle with the "
            "tangent' is false (pi/2 + theta measured from the opposite tangent direction is the "
            "same angle). Correct argument: in a concentric annulus reflection off either circle "
            "preserves the angular momentum about the centre, nonzero at entry, so the robot "
            "advances monotonically; straight pieces preserve the along-pipe component; hence it "
            "never reverses. Caveats: false if the terminal exit is a side window with a closed "
            "end face (the last pipe is then an EB that can send the robot back, e.g. the Case 7 "
            "run [5], y0 1/2, slope 9/2), and the robot can still touch the two exit corners."
        ),
    ),
    Statement(
        id="apx:B/remark",
        kind="remark",
        title=(
            "Unfolding of an L-shaped pipe at pi/4"
        ),
        statement=(
            "Figure~\\ref{fig:tiling} illustrates the unfolding: a single traversal from "
            "entrance to exit corresponds to a straight line across one unfolded square of side "
            "length $L_1 + 2d + L_2$, and each additional pass corresponds to entering an "
            "adjacent copy, so after $n$ passes the trajectory is a line across $n$ stacked "
            "squares. [Appendix B:] A specular bounce off a wall is geometrically identical to "
            "letting the trajectory continue \\emph{straight} while reflecting the pipe across "
            "that wall. Since the robot moves at $\\pi/4$, every unit of travel advances it "
            "equally along the pipe and across it, so traversing a pipe of length $L$ also "
            "accumulates $L$ of cross-travel, spread over $L/d$ bounces "
            "(Fig.~\\ref{fig:unfold}). Unfolding those bounces turns the zig-zag into a single "
            "diagonal, and the $L/d$ reflected copies tile an $L\\times L$ square whose main "
            "diagonal is the unfolded path. For an L-shaped chain we unfold each arm in turn "
            "(Fig.~\\ref{fig:tiling}): the horizontal arm reflects across its top/bottom walls "
            "into an $L_1\\times L_1$ square, the corner contributes a $d\\times d$ square, and "
            "the vertical arm reflects across its left/right walls into an $L_2\\times L_2$ "
            "square. The three squares meet corner-to-corner along the diagonal of an "
            "$(L_1+d+L_2)$-square, so escape reduces to asking whether that straight diagonal "
            "reaches the unfolded exit."
        ),
        formalization=(
            "At slope 1 in a chain [L1, L2] the unfolded trajectory is the main diagonal of an "
            "(L1 + d + L2)-square (d = 1) and the robot escapes iff that diagonal meets the "
            "unfolded exit. Formula: outcome(chain, y0, 1) = exit <=> diagonal meets unfolded "
            "exit."
        ),
        readings=(
            (
                "SPEC corner rule (diagonal through an unfolded corner = corner)"
            ),
            (
                "square side L1 + d + L2 (Appendix B) vs L1 + 2d + L2 (Sec. 4 text)"
            ),
            (
                "corners ignored"
            ),
        ),
        method=(
            "engine-search: slope-1 L-shaped chains with half-integer lengths."
        ),
        suspicion=(
            "Heuristic with caveats: each arm of length L does unfold to an L x L block at slope "
            "1, but the diagonal can pass through an unfolded corner: [5, 5/2], right, end, y0 "
            "1/2, slope 1 -> corner (4,-5/2) after 8 bounces. The figure starts the path at the "
            "corner (0,0) (y0 = 0), a corner start under SPEC; and the d x d 'corner square' "
            "ignores the end-wall bounce inside J_1 (Case 2), where the along-pipe direction "
            "reverses. Self-contradiction: Sec. 4 says the square has side L1 + 2d + L2, "
            "Appendix B says L1 + d + L2; 'each additional pass enters an adjacent copy' is "
            "unsupported."
        ),
    ),
)

BY_ID: dict[str, Statement] = {st.id: st for st in STATEMENTS}

assert len(BY_ID) == len(STATEMENTS), "duplicate statement ids"
assert all(st.kind in KINDS for st in STATEMENTS)
assert all(st.method_kind in METHODS for st in STATEMENTS)
assert all(st.readings for st in STATEMENTS)
