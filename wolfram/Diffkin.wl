(* ::Package:: *)

(* Diffkin: forward kinematics and the space, body and hybrid Jacobians of serial
   manipulators, in the Wolfram Language; runs in Mathematica and in Mathics3.

   It follows the lesson's Mathematica route: the pose T(q) is a product of homogeneous
   transforms F_1 ... F_m, the joints' written as functions of their values (DH rows, or
   exponentials of PoE screws); D gives their derivatives; the space Jacobian is
   [V_s] = T' T^-1 (section 3 of the lesson), the body Jacobian Ad(T^-1) J_space, and the
   hybrid one turns both halves of the body one into world axes. Conventions (twist order
   (omega, v), frames, DH, mimic joints) are diffkin's, spec/CONVENTIONS.md.

   Get["wolfram/Diffkin.wl"];
   robot = DiffkinRobot[<|"dh" -> <|"convention" -> "standard", "joints" -> {
       <|"type" -> "revolute", "a" -> 1, "alpha" -> 0, "d" -> 0, "theta" -> 0|>,
       <|"type" -> "revolute", "a" -> 4/5, "alpha" -> 0, "d" -> 0, "theta" -> 0|>}|>|>];
   DiffkinJacobian[robot, {0.5, -0.3}, "hybrid"]
*)

BeginPackage["Diffkin`"];

DiffkinRobot::usage = "DiffkinRobot[model] is the robot of a model association with the fields of \
a diffkin model file (spec/CONVENTIONS.md section 8): \"dh\" (\"convention\", \"joints\") or \"poe\" \
(\"form\", \"screws\", \"M\", \"joints\", and, for DiffkinFrames, \"link_frames\"), and optionally \"angle_unit\", \"base\", \"tool\", each \
joint's \"name\" and \"mimic\", and the off-chain leaders \"off_chain\" of \"dh\" or \"poe\" (section 6.5). \
It is a Failure for a model of another shape, and with code \"bad_mimic\" for a mimic whose leader is neither \
an independent joint of the chain nor an off-chain leader.";
DiffkinFK::usage = "DiffkinFK[robot, q] is the end-effector pose T_w_e(q) = base T_chain(q) tool, 4 x 4.";
DiffkinJacobian::usage = "DiffkinJacobian[robot, q, frame] is the 6 x n Jacobian in frame \"space\", \
\"body\" or \"hybrid\", rows (omega, v).";
DiffkinKinematics::usage = "DiffkinKinematics[robot, q] is <|\"T\" -> T, \"J_space\" -> Js, \"J_body\" -> Jb, \
\"J_hybrid\" -> Jh|>; DiffkinKinematics[robot, q, frames] adds \"frames\" -> DiffkinFrames[robot, q, frames] from \
the same walk. Either is a Failure with code \"q_shape\" or \"non_finite\" for q that is not n finite numbers, \"out_of_range\" for a value beyond 1e100.";
DiffkinFrames::usage = "DiffkinFrames[robot, q, frames] is, for each frame {k, X} of the list frames (a frame \
fixed on link k, k = 0 the base, k = 1, ..., chain size the link after chain joint k, X its pose T_link_frame in \
the link's frame; spec/CONVENTIONS.md section 6.7), <|\"T\" -> T_w_f, \"J_space\" -> ..., \"J_body\" -> ..., \
\"J_hybrid\" -> ...|>: the joints after link k contribute nothing. A DH robot's link frames are its DH frames; a \
PoE robot has link frames where its model gives \"link_frames\" (the pose of every link 1, ..., chain size at \
q = 0). A Failure for q as in DiffkinKinematics, with code \"out_of_range\" for k outside 0 ... chain size, \
\"wrong_shape\" for an X that is not 4 x 4 and \"missing_field\" for a link of a PoE robot without link frames.";
DiffkinSpaceJacobianByProducts::usage = "DiffkinSpaceJacobianByProducts[robot, q] is J_space from \
[V_s] = T' T^-1 with every dT/dq_k multiplied out by the product rule: the lesson's route taken \
literally, slower than DiffkinJacobian, which factors it.";
DiffkinDof::usage = "DiffkinDof[robot] is the number n of joint variables, the entries of q: the chain's \
independent joints and its off-chain leaders (followers of mimic joints excluded).";
DiffkinVariableNames::usage = "DiffkinVariableNames[robot] is the name of each joint variable k, the entries of q, \
in their order (spec/CONVENTIONS.md section 6.5): the chain's independent joints and its off-chain leaders, in \
chain order, an off-chain leader at its first follower's place.";
DiffkinHat::usage = "DiffkinHat[w] is the skew matrix [w] of a 3-vector; DiffkinHat[V] the 4 x 4 [V] of a twist (omega, v).";
DiffkinVee::usage = "DiffkinVee[X] is the twist (omega, v) of a 4 x 4 matrix [V]; the inverse of DiffkinHat.";
DiffkinTwistExp::usage = "DiffkinTwistExp[S, x] is e^([S] x) for a screw S = (omega, v) with a unit omega, \
or omega = 0 and a unit v (a slide).";
DiffkinRigidInverse::usage = "DiffkinRigidInverse[T] is T^-1 of a rigid transform, (R^T, -R^T p).";

Begin["`Private`"];

(* Two index spaces (spec/CONVENTIONS.md section 6.5): chain joints i, the moving joints
   from base to tip, followers included; and joint variables k, the entries of q. A robot is
   DiffkinRobot[<|"variables", "joints", "factors", ...|>]: variables[[k]] is the name of
   variable k; the factors are constant 4 x 4 matrices or {"joint", i} for chain joint i,
   whose motion is motions[[i]] in the variable x (and its derivative dmotions[[i]] =
   D[motions[[i]], x]); joints[[i]] is {k, m, c}: chain joint i's value is m q[[k]] + c (a
   follower of a mimic joint has m and c of its mimic, k its leader's variable). *)

fail[code_String, message_String] := Failure[code, <|"MessageTemplate" -> message|>];

(* Key tests and look-ups with a default, written out: Mathics3 has no KeyExistsQ, and its
   Lookup does not evaluate. *)
has[a_Association, key_String] := MemberQ[Keys[a], key];
get[a_Association, key_String, default_] := If[has[a, key], a[key], default];

DiffkinHat[w_ /; Length[w] == 3] := {{0, -w[[3]], w[[2]]}, {w[[3]], 0, -w[[1]]}, {-w[[2]], w[[1]], 0}};
DiffkinHat[V_ /; Length[V] == 6] := Join[MapThread[Append, {DiffkinHat[V[[1 ;; 3]]], V[[4 ;; 6]]}], {{0, 0, 0, 0}}];

DiffkinVee[X_ /; Dimensions[X] == {4, 4}] := {X[[3, 2]], X[[1, 3]], X[[2, 1]], X[[1, 4]], X[[2, 4]], X[[3, 4]]};

rigid[R_, p_] := Join[MapThread[Append, {R, p}], {{0, 0, 0, 1}}];

DiffkinRigidInverse[T_] := With[{Rt = Transpose[T[[1 ;; 3, 1 ;; 3]]]}, rigid[Rt, -Rt . T[[1 ;; 3, 4]]]];

(* The exponential of a screw (Rodrigues' formula and its translation, Modern Robotics
   eq. 3.88): right for a unit omega only, which is why screws are normalised first. *)
DiffkinTwistExp[S_, x_] := Module[{w = S[[1 ;; 3]], v = S[[4 ;; 6]], W},
  If[w == {0, 0, 0},
    rigid[IdentityMatrix[3], v x],
    W = DiffkinHat[w];
    rigid[IdentityMatrix[3] + Sin[x] W + (1 - Cos[x]) W . W,
      (IdentityMatrix[3] x + (1 - Cos[x]) W + (x - Sin[x]) W . W) . v]]];

rotX[t_] := {{1, 0, 0, 0}, {0, Cos[t], -Sin[t], 0}, {0, Sin[t], Cos[t], 0}, {0, 0, 0, 1}};
rotZ[t_] := {{Cos[t], -Sin[t], 0, 0}, {Sin[t], Cos[t], 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
trans[x_, y_, z_] := {{1, 0, 0, x}, {0, 1, 0, y}, {0, 0, 1, z}, {0, 0, 0, 1}};

(* A DH row as a function of the joint value x (spec/CONVENTIONS.md section 6.2): standard
   A = Rz(theta) Tz(d) Tx(a) Rx(alpha), modified A = Rx(alpha) Tx(a) Rz(theta) Tz(d), x
   added to theta (revolute) or d (prismatic). *)
dhRow[row_, convention_, scale_, x_] := Module[{a = row["a"], alpha = scale row["alpha"], d = row["d"],
    theta = scale row["theta"]},
  If[get[row, "type", "revolute"] == "prismatic", d = d + x, theta = theta + x];
  If[convention == "modified",
    rotX[alpha] . trans[a, 0, 0] . rotZ[theta] . trans[0, 0, d],
    rotZ[theta] . trans[0, 0, d] . trans[a, 0, 0] . rotX[alpha]]];

(* A screw made unit as diffkin reads it (spec/CONVENTIONS.md section 5): the direction
   of omega, through the point omega x v, with pitch omega . v. *)
unitScrew[S_] := Module[{w = S[[1 ;; 3]], v = S[[4 ;; 6]], u},
  If[Norm[w] == 0, Join[w, v / Norm[v]],
    u = w / Norm[w]; Join[u, -Cross[u, Cross[w, v]] + (w . v) u]]];

jointRows[model_] := If[has[model, "dh"], model["dh"]["joints"],
  get[model["poe"], "joints", ConstantArray[<||>, Length[model["poe"]["screws"]]]]];

prismaticQ[model_, i_] := If[has[model, "dh"],
  get[model["dh"]["joints"][[i]], "type", "revolute"] == "prismatic",
  model["poe"]["screws"][[i, 1 ;; 3]] == {0, 0, 0}];

(* The names of the joint variables (section 6.5): walking the chain joints, each
   independent joint, and each off-chain leader at its first follower. *)
variableNames[model_] := Module[{rows = jointRows[model], section, offChain, names = {}, name, leader},
  section = If[has[model, "dh"], model["dh"], model["poe"]];
  offChain = #["name"] & /@ get[section, "off_chain", {}];
  Do[name = get[rows[[i]], "name", "joint" <> ToString[i]];
    If[!has[rows[[i]], "mimic"], AppendTo[names, name],
      leader = rows[[i]]["mimic"]["joint"];
      If[MemberQ[offChain, leader] && !MemberQ[names, leader], AppendTo[names, leader]]],
    {i, Length[rows]}];
  names];

(* {k, m, c} of every chain joint i: q[[k]] drives it as m q[[k]] + c (section 6.5); for a
   mimic whose leader is no joint variable (missing, or itself a follower), the leader's name. *)
jointMap[model_, scale_, variables_] := Module[{rows = jointRows[model], names},
  names = Table[get[rows[[i]], "name", "joint" <> ToString[i]], {i, Length[rows]}];
  Table[If[has[rows[[i]], "mimic"],
      If[MemberQ[variables, rows[[i]]["mimic"]["joint"]],
        {Position[variables, rows[[i]]["mimic"]["joint"]][[1, 1]], get[rows[[i]]["mimic"], "multiplier", 1],
          get[rows[[i]]["mimic"], "offset", 0] If[prismaticQ[model, i], 1, scale]},
        rows[[i]]["mimic"]["joint"]],
      {Position[variables, names[[i]]][[1, 1]], 1, 0}], {i, Length[rows]}]];

(* A model becomes DiffkinRobot[<|"factors" -> ...|>], which stays as it is. *)
DiffkinRobot[model_Association /; !has[model, "factors"]] := If[Length[Intersection[Keys[model], {"dh", "poe"}]] != 1,
  fail["model_form", "a model has exactly one of \"dh\" and \"poe\""],
  Module[{scale, variables, joints, unknown},
    scale = If[get[model, "angle_unit", "rad"] == "deg", Degree, 1];
    variables = variableNames[model];
    joints = jointMap[model, scale, variables];
    unknown = Select[joints, StringQ];
    If[unknown =!= {},
      fail["bad_mimic", "a mimic's joint \"" <> unknown[[1]] <> "\" is no independent joint of the chain " <>
        "nor one of its off-chain leaders"],
      robotOf[model, scale, variables, joints]]]];

robotOf[model_, scale_, variables_, joints_] := Module[{factors, motions, dmotions, x, n, base, tool, r},
  base = get[model, "base", IdentityMatrix[4]];
  tool = get[model, "tool", IdentityMatrix[4]];
  If[has[model, "dh"],
    motions = dhRow[#, model["dh"]["convention"], scale, x] & /@ model["dh"]["joints"];
    factors = Join[{base}, Table[{"joint", i}, {i, Length[motions]}], {tool}],
    motions = DiffkinTwistExp[unitScrew[#], x] & /@ model["poe"]["screws"];
    n = Length[motions];
    factors = Join[{base}, If[model["poe"]["form"] == "space",
      Append[Table[{"joint", i}, {i, n}], model["poe"]["M"]],
      Prepend[Table[{"joint", i}, {i, n}], model["poe"]["M"]]], {tool}]];
  (* Functions of the joint value: unlike expressions in x they are not evaluated again
     each time the robot is read, which costs Mathics3 more than the kinematics. The
     twist of each motion, A' A^-1 = e^([S] x) [S] e^(-[S] x) C^-1 ... for a motion
     C e^([S] x) C', is the same at every x; it is taken at x = 0, where A' and A are numbers
     (a product of the symbolic matrices would cost Mathics3 seconds). *)
  dmotions = D[motions, x];
  r = <|"variables" -> variables, "joints" -> joints, "base" -> base,
    "factors" -> Select[factors, # =!= IdentityMatrix[4] &],
    "motions" -> (Function[Evaluate[x], Evaluate[#]] & /@ motions),
    "dmotions" -> (Function[Evaluate[x], Evaluate[#]] & /@ dmotions),
    "twists" -> MapThread[DiffkinVee[(#2 /. x -> 0) . DiffkinRigidInverse[#1 /. x -> 0]] &, {motions, dmotions}]|>;
  Which[has[model, "dh"], DiffkinRobot[Append[r, "links" -> ConstantArray["identity", Length[motions]]]],
    !has[model["poe"], "link_frames"], DiffkinRobot[Append[r, "links" -> None]],
    Dimensions[model["poe"]["link_frames"]] != {Length[motions], 4, 4},
      fail["wrong_shape", "poe.link_frames: expected " <> ToString[Length[motions]] <> " poses of 4 x 4, got " <>
        ToString[Short[model["poe"]["link_frames"]], InputForm]],
    True, DiffkinRobot[Append[r, "links" -> linkOffsets[r, model["poe"]["link_frames"]]]]]];

(* A DH robot's link k is the frame after joint k's factor (spec/CONVENTIONS.md section 6.6).
   A PoE robot's link k moves with that frame too, at a fixed offset: the inverse of the
   frame at q = 0 times the link's given pose at q = 0. *)
linkOffsets[r_, poses_] := Module[{after},
  after = walk[r["factors"], r["motions"], jointValues[r["joints"], ConstantArray[0, Length[r["variables"]]]]][[3]];
  Table[DiffkinRigidInverse[after[[k]]] . poses[[k]], {k, Length[poses]}]];

DiffkinDof[DiffkinRobot[r_Association]] := Length[r["variables"]];

DiffkinVariableNames[DiffkinRobot[r_Association]] := r["variables"];

(* Each chain joint's value at q: m q[[k]] + c. *)
jointValues[joints_, q_] := (#[[2]] q[[#[[1]]]] + #[[3]]) & /@ joints;

(* The product of the factors at q, the products of those before each chain joint's, and
   of those up to it, its own included. *)
walk[factors_, motions_, values_] := Module[{P = IdentityMatrix[4], before = {}, after = {}},
  Do[If[MatchQ[f, {"joint", _}],
      AppendTo[before, P]; P = P . motions[[f[[2]]]][values[[f[[2]]]]]; AppendTo[after, P],
      P = P . f], {f, factors}];
  {P, before, after}];

(* [V_s] = T' T^-1 = sum over the chain joints of (F_1 ... F_{s-1}) (F_s' F_s^-1)
   (F_1 ... F_{s-1})^-1 qdot: with P the product before joint i's factor, its column is
   Ad_P xi_i (the lesson's section 3), xi_i = vee(F_s' F_s^-1). A follower's column, times
   its multiplier, adds to its leader's (spec/CONVENTIONS.md section 6.5). The hybrid
   column is (omega, v + omega x p) and the body one (R^T omega, R^T (v + omega x p)):
   Jh = [[I, 0], [-[p], I]] Js and Jb = [[R^T, 0], [0, R^T]] Jh (section 4). *)
spaceColumns[twists_, before_] := Table[Module[{w = before[[i, 1 ;; 3, 1 ;; 3]] . twists[[i, 1 ;; 3]]},
    Join[w, before[[i, 1 ;; 3, 1 ;; 3]] . twists[[i, 4 ;; 6]] + Cross[before[[i, 1 ;; 3, 4]], w]]], {i, Length[before]}];

(* The columns of the joint variables from chain joints 1 ... k, for k = 0 ... the chain's
   size: a follower's, times its multiplier, added to its leader's. *)
variableColumns[joints_, chainColumns_, dof_] := FoldList[
  ReplacePart[#1, joints[[#2, 1]] -> #1[[joints[[#2, 1]]]] + joints[[#2, 2]] chainColumns[[#2]]] &,
  Table[ConstantArray[0, 6], {dof}], Range[Length[joints]]];

(* The three Jacobians of a frame at pose T from its space columns: the hybrid v + omega x p
   is v - [p] omega, the body ones R^T omega and R^T v; whole 3 x n blocks at once, since each
   operation, not its size, costs Mathics3 the time. *)
jacobians[T_, columns_] := Module[{Js = Transpose[columns], Rt = Transpose[T[[1 ;; 3, 1 ;; 3]]], W, V},
  W = Js[[1 ;; 3]];
  V = Js[[4 ;; 6]] - DiffkinHat[T[[1 ;; 3, 4]]] . W;
  <|"T" -> T, "J_space" -> Js, "J_hybrid" -> Join[W, V], "J_body" -> Join[Rt . W, Rt . V]|>];

(* The end effector's kinematics, and those of the frames {k, X} on links (section 6.7): a
   frame's pose is link k's times X, and only the chain joints up to k move it. One walk for
   all; the robot is bound to a local symbol once, since Mathics3 evaluates a rule's
   argument again wherever the rule's body names it. *)
kinematics[robot_, q_, frames_] := Module[{r = robot, T, before, after, columns, ee, pose},
  {T, before, after} = walk[r["factors"], r["motions"], jointValues[r["joints"], q]];
  columns = variableColumns[r["joints"], spaceColumns[r["twists"], before], Length[r["variables"]]];
  ee = jacobians[T, Last[columns]];
  If[frames === {}, ee, Append[ee, "frames" -> Table[
    pose = Which[f[[1]] == 0, r["base"], r["links"][[f[[1]]]] === "identity", after[[f[[1]]]],
      True, after[[f[[1]]]] . r["links"][[f[[1]]]]];
    jacobians[If[f[[2]] === "identity", pose, pose . f[[2]]], columns[[f[[1]] + 1]]],
    {f, frames}]]]];

(* The same J_space with T' multiplied out: dT/dq_k = F_1 ... F_s' ... F_m for each chain
   joint driven by q_k (the product rule), then vee(dT/dq_k T^-1). *)
DiffkinSpaceJacobianByProducts[DiffkinRobot[r_Association], q_] := Module[{joints = r["joints"], factors, values,
    mats, T, slots, dT},
  factors = r["factors"];
  values = jointValues[joints, q];
  mats = Replace[factors, {"joint", i_} :> r["motions"][[i]][values[[i]]], {1}];
  T = Dot @@ mats;
  slots = Flatten[Position[factors, {"joint", _}, {1}]];
  dT = Table[Total[Table[If[joints[[i, 1]] == k,
      joints[[i, 2]] Dot @@ ReplacePart[mats, slots[[i]] -> r["dmotions"][[i]][values[[i]]]],
      ConstantArray[0, {4, 4}]], {i, Length[joints]}]], {k, Length[r["variables"]]}];
  Transpose[DiffkinVee[# . DiffkinRigidInverse[T]] & /@ dT]];

checkedQ[robot_, q_] := Which[
  !VectorQ[q] || Length[q] != DiffkinDof[robot],
    fail["q_shape", "q: expected " <> ToString[DiffkinDof[robot]] <> " joint values, got " <> ToString[q, InputForm]],
  !VectorQ[q, NumberQ],
    fail["non_finite", "q: expected finite numbers, got " <> ToString[q, InputForm]],
  Max[Abs[q]] > 10^100,
    fail["out_of_range", "q: expected joint values of magnitude at most 1e100, got " <> ToString[q, InputForm]],
  True, True];

DiffkinKinematics[robot_DiffkinRobot, q_] := DiffkinKinematics[robot, q, {}];

(* The first frame of a list that DiffkinFrames cannot take, as a Failure, or True. *)
framesCheckedQ[r_, frames_] := Module[{size = Length[r["joints"]], problem = True},
  Do[If[problem === True, problem = Which[
      !ListQ[f] || Length[f] != 2 || !IntegerQ[f[[1]]],
        fail["wrong_shape", "frames: expected {k, X} pairs, got " <> ToString[Short[f], InputForm]],
      f[[1]] < 0 || f[[1]] > size,
        fail["out_of_range", "frames: link " <> ToString[f[[1]]] <> " is not in 0 ... " <> ToString[size]],
      f[[2]] =!= "identity" && Dimensions[f[[2]]] != {4, 4},
        fail["wrong_shape", "frames: X of link " <> ToString[f[[1]]] <> ": expected 4 x 4, got " <>
          ToString[Short[f[[2]]], InputForm]],
      f[[1]] > 0 && r["links"] === None,
        fail["missing_field", "frames: link " <> ToString[f[[1]]] <> ": a PoE model gives link frames only with " <>
          "poe.link_frames"],
      True, True]], {f, frames}];
  problem];

DiffkinKinematics[robot_DiffkinRobot, q_, frames_List] := Module[{rob = robot, ok},
  ok = checkedQ[rob, q];
  If[ok === True, ok = framesCheckedQ[rob[[1]], frames]];
  If[ok === True, kinematics[rob[[1]], q, frames], ok]];

DiffkinKinematics[other_, q_, frames_] := fail["wrong_type", "expected a DiffkinRobot and a list of frames, got " <>
  ToString[Short[other], InputForm]];

DiffkinFrames[robot_, q_, frames_] := With[{k = DiffkinKinematics[robot, q, frames]},
  If[AssociationQ[k], get[k, "frames", {}], k]];

DiffkinKinematics[other_, q_] := fail["wrong_type", "expected a DiffkinRobot, got " <> ToString[Short[other], InputForm]];

DiffkinFK[robot_, q_] := With[{k = DiffkinKinematics[robot, q]}, If[AssociationQ[k], k["T"], k]];

DiffkinJacobian[robot_, q_, frame_String] := With[{k = DiffkinKinematics[robot, q]},
  Which[!AssociationQ[k], k,
    MemberQ[{"space", "body", "hybrid"}, frame], k["J_" <> frame],
    True, fail["unknown_frame", "frame: expected space, body or hybrid, got " <> frame]]];

End[];
EndPackage[];
