package io.github.diffkin;

import java.io.IOException;
import java.io.StringReader;
import java.nio.charset.StandardCharsets;
import java.util.ArrayDeque;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.Collections;
import java.util.Deque;
import java.util.HashMap;
import java.util.HashSet;
import java.util.LinkedHashMap;
import java.util.List;
import java.util.Map;
import java.util.Set;
import java.util.TreeMap;
import java.util.TreeSet;
import java.util.regex.Matcher;
import java.util.regex.Pattern;
import javax.xml.XMLConstants;
import javax.xml.parsers.DocumentBuilder;
import javax.xml.parsers.DocumentBuilderFactory;
import javax.xml.parsers.ParserConfigurationException;
import org.w3c.dom.Element;
import org.w3c.dom.Node;
import org.xml.sax.InputSource;
import org.xml.sax.SAXException;
import org.xml.sax.SAXParseException;
import org.xml.sax.helpers.DefaultHandler;

/**
 * The {@code urdf} module: the serial chain between two links of a URDF (spec/CONVENTIONS.md,
 * sections 6.4 and 6.5), read with the JDK's DOM parser, and a robot written back as URDF.
 * Every error message starts with the source.
 */
final class Urdf {
    /** What C's {@code strtod} reads as a decimal number. */
    private static final Pattern NUMBER = Pattern.compile("[+-]?(\\d+\\.?\\d*|\\.\\d+)([eE][+-]?\\d+)?");
    /** What {@code strtod} reads as a hexadecimal number; Java needs its binary exponent. */
    private static final Pattern HEX =
            Pattern.compile("[+-]?0[xX]([\\da-fA-F]+\\.?[\\da-fA-F]*|\\.[\\da-fA-F]+)([pP][+-]?\\d+)?");
    /** What {@code strtod} reads as an infinity or a NaN. */
    private static final Pattern NOT_FINITE = Pattern.compile("[+-]?(inf|infinity|nan)", Pattern.CASE_INSENSITIVE);

    private static final Set<String> MOVING = Set.of("revolute", "continuous", "prismatic");
    /**
     * The bound that stands for none in an exported URDF (spec/CONVENTIONS.md, section 8):
     * effort and velocity, and the missing limits of a prismatic joint.
     */
    static final String NO_LIMIT = "1e9";

    /** One {@code <joint>}; {@code leader} is null without a {@code <mimic>}. */
    private record Joint(
            String name,
            String type,
            String parent,
            String child,
            double[] origin,
            double[] axis,
            double lower,
            double upper,
            String leader,
            double multiplier,
            double offset) {}

    /** The links (sorted), the joints by name (sorted), and the joint above each child link. */
    private record Tree(Set<String> links, Map<String, Joint> joints, Map<String, String> parentJoint) {}

    private final String source;

    private Urdf(String source) {
        this.source = source;
    }

    /**
     * @param text   URDF text, one leading byte-order mark allowed (spec/CONVENTIONS.md, section 8.1)
     * @param base   the link the chain starts at; null or empty for the only root
     * @param tip    the link the chain ends at; null or empty for the only leaf below {@code base}
     * @param source what to call the text in messages; null for {@code <urdf>}
     * @return the robot along the chain, named after {@code <robot name>}
     */
    static Robot read(String text, String base, String tip, String source) {
        String body = text.startsWith("\uFEFF") ? text.substring(1) : text;
        return new Urdf(source == null ? "<urdf>" : source).robot(body, base, tip);
    }

    private DiffkinException fail(String code, String what) {
        return new DiffkinException(code, source + ": " + what);
    }

    private Robot robot(String text, String base, String tip) {
        Element robot = parse(text);
        if (!robot.getTagName().equals("robot")) {
            throw fail("missing_field", "expected a <robot> root element, got <" + robot.getTagName() + ">");
        }
        Tree tree = tree(robot);
        checkAcyclic(tree);
        String from = base == null || base.isEmpty() ? root(tree) : base;
        String to = tip == null || tip.isEmpty() ? onlyLeaf(tree.joints(), from) : tip;
        requireLink("base", from, tree.links());
        requireLink("tip", to, tree.links());
        List<Joint> chain = chain(tree, from, to);
        List<String> links = new ArrayList<>(List.of(from));
        chain.stream().filter(j -> !j.type().equals("fixed")).forEach(j -> links.add(j.child()));
        return build(chain, tree.joints())
                .withName(robot.getAttribute("name"))
                .withLinks(links, namedFrames(tree, links), source + ": ");
    }

    /**
     * The other links rigidly attached to a chain link through fixed joints only
     * (spec/CONVENTIONS.md, section 6.7), each with the product of the fixed origins from that
     * link: those that hang from it, and for the base link also the links it hangs from and what
     * hangs from those. By link, then breadth first, joints in name order; above the base, each
     * link up, then what hangs from it.
     */
    private List<NamedFrame> namedFrames(Tree tree, List<String> links) {
        Map<String, List<Joint>> fixedBelow = new HashMap<>();
        for (Joint j : tree.joints().values()) {
            if (j.type().equals("fixed")) {
                fixedBelow.computeIfAbsent(j.parent(), k -> new ArrayList<>()).add(j);
            }
        }
        Set<String> chainLinks = new HashSet<>(links);
        List<NamedFrame> frames = new ArrayList<>();
        for (int k = 0; k < links.size(); k++) {
            hang(new NamedFrame(links.get(k), k, SE3.identity(new double[16])), null, fixedBelow, chainLinks, frames);
        }
        String below = links.get(0);
        double[] belowInBase = SE3.identity(new double[16]);
        for (String up = tree.parentJoint().get(below);
                up != null && tree.joints().get(up).type().equals("fixed");
                up = tree.parentJoint().get(below)) {
            Joint j = tree.joints().get(up);
            double[] T = SE3.multiply(belowInBase, SE3.inverse(j.origin(), new double[16]), new double[16]);
            Validation.rigid(T, source + ": frame " + Names.quote(j.parent()));
            NamedFrame parent = new NamedFrame(j.parent(), 0, T);
            frames.add(parent);
            hang(parent, below, fixedBelow, chainLinks, frames);
            below = j.parent();
            belowInBase = T;
        }
        return frames;
    }

    /** Adds every link below {@code from} through fixed joints, but {@code skip}, breadth first. */
    private void hang(
            NamedFrame from,
            String skip,
            Map<String, List<Joint>> fixedBelow,
            Set<String> chainLinks,
            List<NamedFrame> frames) {
        Deque<NamedFrame> todo = new ArrayDeque<>();
        todo.add(from);
        while (!todo.isEmpty()) {
            NamedFrame above = todo.poll();
            for (Joint j : fixedBelow.getOrDefault(above.name(), List.of())) {
                if (chainLinks.contains(j.child()) || j.child().equals(skip)) {
                    continue;
                }
                double[] T = SE3.multiply(above.transform(), j.origin(), new double[16]);
                Validation.rigid(T, source + ": frame " + Names.quote(j.child()));
                NamedFrame frame = new NamedFrame(j.child(), from.link(), T);
                frames.add(frame);
                todo.add(frame);
            }
        }
    }

    /** The {@code <link>} and {@code <joint>} children of {@code <robot>}, checked to form a forest. */
    private Tree tree(Element robot) {
        Tree tree = new Tree(new TreeSet<>(), new TreeMap<>(), new HashMap<>());
        for (Element e : children(robot, "link")) {
            String link = name(e, "<link>");
            if (!tree.links().add(link)) {
                throw fail("duplicate_name", "link " + Names.quote(link) + " is defined twice");
            }
        }
        for (Element e : children(robot, "joint")) {
            Joint j = joint(e);
            for (String link : List.of(j.parent(), j.child())) {
                if (!tree.links().contains(link)) {
                    throw fail(
                            "urdf_missing_link",
                            "joint " + Names.quote(j.name()) + " names link " + Names.quote(link)
                                    + ", which is not defined");
                }
            }
            String other = tree.parentJoint().putIfAbsent(j.child(), j.name());
            if (other != null) {
                throw fail(
                        "urdf_two_parents",
                        "link " + Names.quote(j.child()) + " has two parents, through joints " + Names.quote(other)
                                + " and " + Names.quote(j.name()));
            }
            if (tree.joints().putIfAbsent(j.name(), j) != null) {
                throw fail("duplicate_name", "joint " + Names.quote(j.name()) + " is defined twice");
            }
        }
        return tree;
    }

    /** The joints from link {@code from} down to link {@code to}, in chain order. */
    private List<Joint> chain(Tree tree, String from, String to) {
        List<Joint> chain = new ArrayList<>();
        for (String link = to;
                !link.equals(from);
                link = chain.get(chain.size() - 1).parent()) {
            String joint = tree.parentJoint().get(link);
            if (joint == null) {
                throw fail(
                        "not_in_chain",
                        "tip link " + Names.quote(to) + " is not a descendant of base link "
                                + Names.quote(from) + "; descendants of " + Names.quote(from) + ": "
                                + list(descendants(tree.joints(), from)));
            }
            chain.add(tree.joints().get(joint));
        }
        Collections.reverse(chain);
        return chain;
    }

    /** Parses with DOCTYPE declarations refused, so no external entity or DTD is ever read. */
    private Element parse(String text) {
        try {
            DocumentBuilderFactory factory = DocumentBuilderFactory.newInstance();
            factory.setFeature("http://apache.org/xml/features/disallow-doctype-decl", true);
            factory.setFeature(XMLConstants.FEATURE_SECURE_PROCESSING, true);
            factory.setAttribute(XMLConstants.ACCESS_EXTERNAL_DTD, "");
            factory.setAttribute(XMLConstants.ACCESS_EXTERNAL_SCHEMA, "");
            factory.setXIncludeAware(false);
            factory.setExpandEntityReferences(false);
            DocumentBuilder builder = factory.newDocumentBuilder();
            builder.setErrorHandler(new DefaultHandler());
            return builder.parse(new InputSource(new StringReader(text))).getDocumentElement();
        } catch (SAXParseException e) {
            String line = e.getLineNumber() > 0 ? " at line " + e.getLineNumber() : "";
            throw fail("xml_syntax", "not well-formed XML" + line + ": " + Names.ascii(String.valueOf(e.getMessage())));
        } catch (SAXException | IOException e) {
            throw fail("xml_syntax", "not well-formed XML: " + Names.ascii(String.valueOf(e.getMessage())));
        } catch (ParserConfigurationException e) {
            throw new IllegalStateException("the JDK's XML parser refuses the secure configuration", e);
        }
    }

    private static List<Element> children(Element parent, String tag) {
        List<Element> out = new ArrayList<>();
        for (Node node = parent.getFirstChild(); node != null; node = node.getNextSibling()) {
            if (node instanceof Element e && e.getTagName().equals(tag)) {
                out.add(e);
            }
        }
        return out;
    }

    private static Element child(Element parent, String tag) {
        List<Element> found = children(parent, tag);
        return found.isEmpty() ? null : found.get(0);
    }

    /** The {@code link} attribute of a {@code <parent>} or {@code <child>}, else the {@code name}. */
    private String name(Element e, String where) {
        String attribute =
                e != null && (e.getTagName().equals("parent") || e.getTagName().equals("child")) ? "link" : "name";
        if (e == null || e.getAttribute(attribute).isEmpty()) {
            throw fail("missing_field", where + ": the name is missing");
        }
        return e.getAttribute(attribute);
    }

    /** {@code count} space-separated numbers of an attribute, or {@code fallback} when it is absent. */
    private double[] numbers(Element e, String attribute, int count, double[] fallback, String where) {
        if (e == null || !e.hasAttribute(attribute)) {
            return fallback;
        }
        String text = e.getAttribute(attribute);
        String[] tokens = text.isBlank() ? new String[0] : text.strip().split("\\s+");
        double[] values = new double[tokens.length];
        String at = where + " " + attribute + ": expected ";
        for (int i = 0; i < tokens.length; i++) {
            Matcher hex = HEX.matcher(tokens[i]);
            if (NUMBER.matcher(tokens[i]).matches()) {
                values[i] = Double.parseDouble(tokens[i]);
            } else if (hex.matches()) {
                values[i] = Double.parseDouble(hex.group(2) == null ? tokens[i] + "p0" : tokens[i]);
            } else if (NOT_FINITE.matcher(tokens[i]).matches()) {
                values[i] = Double.NaN;
            } else {
                throw fail("wrong_type", at + "numbers, got " + Names.quote(text));
            }
            if (!Double.isFinite(values[i])) {
                throw fail("non_finite", at + "finite numbers, got " + Names.quote(text));
            }
        }
        if (values.length != count) {
            throw fail("wrong_shape", at + count + " numbers, got " + Names.quote(text));
        }
        return values;
    }

    private double number(Element e, String attribute, double fallback, String where) {
        return numbers(e, attribute, 1, new double[] {fallback}, where)[0];
    }

    /** {@code <origin xyz rpy>} as {@code T = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)}, row-major. */
    private double[] origin(Element joint, String where) {
        Element e = child(joint, "origin");
        double[] p = numbers(e, "xyz", 3, new double[3], where + " <origin>");
        double[] rpy = numbers(e, "rpy", 3, new double[3], where + " <origin>");
        double cr = Math.cos(rpy[0]), sr = Math.sin(rpy[0]);
        double cp = Math.cos(rpy[1]), sp = Math.sin(rpy[1]);
        double cy = Math.cos(rpy[2]), sy = Math.sin(rpy[2]);
        return new double[] {
            cy * cp,
            cy * sp * sr - sy * cr,
            cy * sp * cr + sy * sr,
            p[0],
            sy * cp,
            sy * sp * sr + cy * cr,
            sy * sp * cr - cy * sr,
            p[1],
            -sp,
            cp * sr,
            cp * cr,
            p[2],
            0,
            0,
            0,
            1
        };
    }

    private Joint joint(Element e) {
        String name = name(e, "<joint>");
        String where = "joint " + Names.quote(name);
        if (!e.hasAttribute("type")) {
            throw fail("missing_field", where + ": the type is missing");
        }
        String type = e.getAttribute("type");
        String parent = name(child(e, "parent"), where + " <parent>");
        String childLink = name(child(e, "child"), where + " <child>");
        double[] origin = origin(e, where);
        double[] axis = numbers(child(e, "axis"), "xyz", 3, new double[] {1, 0, 0}, where + " <axis>");
        Element limit = child(e, "limit");
        boolean limited = limit != null && !type.equals("continuous");
        double lower = limited ? number(limit, "lower", 0, where + " <limit>") : Double.NEGATIVE_INFINITY;
        double upper = limited ? number(limit, "upper", 0, where + " <limit>") : Double.POSITIVE_INFINITY;
        Element mimic = child(e, "mimic");
        if (mimic == null) {
            return new Joint(name, type, parent, childLink, origin, axis, lower, upper, null, 1, 0);
        }
        if (!mimic.hasAttribute("joint")) {
            throw fail("bad_mimic", where + " <mimic>: the leading joint is missing");
        }
        return new Joint(
                name,
                type,
                parent,
                childLink,
                origin,
                axis,
                lower,
                upper,
                mimic.getAttribute("joint"),
                number(mimic, "multiplier", 1, where + " <mimic>"),
                number(mimic, "offset", 0, where + " <mimic>"));
    }

    private void checkAcyclic(Tree tree) {
        Set<String> rooted = new HashSet<>();
        for (String start : tree.links()) {
            Set<String> path = new HashSet<>();
            for (String link = start; link != null && !rooted.contains(link); ) {
                if (!path.add(link)) {
                    throw fail("urdf_cycle", "the links form a cycle through link " + Names.quote(link));
                }
                String joint = tree.parentJoint().get(link);
                link = joint == null ? null : tree.joints().get(joint).parent();
            }
            rooted.addAll(path);
        }
    }

    private String root(Tree tree) {
        Set<String> roots = new TreeSet<>(tree.links());
        roots.removeAll(tree.parentJoint().keySet());
        if (roots.size() != 1) {
            throw fail(
                    "not_in_chain", "no base link given and the URDF has " + roots.size() + " roots: " + list(roots));
        }
        return roots.iterator().next();
    }

    /** The links below {@code base}, sorted. */
    private static Set<String> descendants(Map<String, Joint> joints, String base) {
        Map<String, List<String>> childrenOf = new HashMap<>();
        for (Joint j : joints.values()) {
            childrenOf.computeIfAbsent(j.parent(), k -> new ArrayList<>()).add(j.child());
        }
        Set<String> out = new TreeSet<>();
        Deque<String> todo = new ArrayDeque<>(List.of(base));
        while (!todo.isEmpty()) {
            for (String child : childrenOf.getOrDefault(todo.pop(), List.of())) {
                if (out.add(child)) {
                    todo.push(child);
                }
            }
        }
        return out;
    }

    private String onlyLeaf(Map<String, Joint> joints, String base) {
        Set<String> leaves = descendants(joints, base);
        joints.values().forEach(j -> leaves.remove(j.parent()));
        if (leaves.size() != 1) {
            throw fail(
                    "not_in_chain",
                    "no tip link given and the tree under " + Names.quote(base) + " has " + leaves.size() + " leaves: "
                            + list(leaves));
        }
        return leaves.iterator().next();
    }

    private void requireLink(String role, String link, Set<String> links) {
        if (!links.contains(link)) {
            throw fail(
                    "not_in_chain", role + " link " + Names.quote(link) + " is not in the URDF; links: " + list(links));
        }
    }

    private static String list(Set<String> names) {
        return names.isEmpty() ? "(none)" : String.join(", ", names);
    }

    /**
     * The canonical chain: fixed joints fold into the next {@code F}; a moving joint's frame is
     * its URDF frame turned by {@code A} so that z is the axis, and {@code L = A^-1} turns it
     * back to the URDF link frame.
     */
    private Robot build(List<Joint> chain, Map<String, Joint> joints) {
        List<Joint> moving = new ArrayList<>();
        List<double[]> F = new ArrayList<>();
        List<double[]> L = new ArrayList<>();
        double[] pending = SE3.identity(new double[16]);
        for (Joint j : chain) {
            if (j.type().equals("fixed")) {
                pending = SE3.multiply(pending, j.origin(), new double[16]);
                continue;
            }
            String where = "joint " + Names.quote(j.name());
            if (!MOVING.contains(j.type())) {
                throw fail(
                        "unsupported_joint",
                        where + ": type " + Names.quote(j.type())
                                + " is not a serial-manipulator joint (revolute, continuous, prismatic or fixed)");
            }
            double[] a = j.axis();
            double norm = Math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
            if (norm <= Validation.ZERO_TOL) {
                throw fail("zero_axis", where + " <axis>: the axis is zero");
            }
            double[] A = alignZ(new double[] {a[0] / norm, a[1] / norm, a[2] / norm});
            F.add(SE3.multiply(SE3.multiply(pending, j.origin(), new double[16]), A, new double[16]));
            pending = SE3.inverse(A, new double[16]);
            L.add(pending);
            moving.add(j);
        }
        List<OffChainJoint> offChain = new ArrayList<>();
        List<JointInfo> info = jointInfo(moving, joints, offChain);
        if (moving.isEmpty()) {
            throw fail("empty_chain", "the chain has no moving joint");
        }
        F.add(pending);
        JointType[] types = moving.stream()
                .map(j -> j.type().equals("prismatic") ? JointType.PRISMATIC : JointType.REVOLUTE)
                .toArray(JointType[]::new);
        return new Robot(
                        concat(F, "chain joint "),
                        types,
                        new double[types.length],
                        concat(L, "link offset "),
                        SE3.identity(new double[16]),
                        SE3.identity(new double[16]))
                .withJointInfo(info, offChain, source + ": ", source + ": ");
    }

    /** The transforms one after the other, each checked rigid and finite. */
    private double[] concat(List<double[]> transforms, String what) {
        double[] out = new double[16 * transforms.size()];
        for (int i = 0; i < transforms.size(); i++) {
            Validation.rigid(transforms.get(i), source + ": " + what + i);
            System.arraycopy(transforms.get(i), 0, out, 16 * i, 16);
        }
        return out;
    }

    /**
     * Names, limits and mimics of the moving joints of the chain. A follower's leader off the
     * chain (section 6.4) must be a revolute, continuous or prismatic joint of the file that
     * follows no other; it joins {@code offChain}, in the order of the first followers, with
     * its type and limits.
     */
    private List<JointInfo> jointInfo(List<Joint> moving, Map<String, Joint> joints, List<OffChainJoint> offChain) {
        Map<String, Integer> index = new HashMap<>();
        for (int i = 0; i < moving.size(); i++) {
            index.put(moving.get(i).name(), i);
        }
        Map<String, Integer> offChainIndex = new HashMap<>();
        List<JointInfo> info = new ArrayList<>();
        for (Joint j : moving) {
            Mimic mimic = null;
            if (j.leader() != null) {
                Integer leader = index.get(j.leader());
                if (leader != null) {
                    mimic = new Mimic(leader, j.multiplier(), j.offset());
                } else {
                    Integer off = offChainIndex.get(j.leader());
                    if (off == null) {
                        off = offChain.size();
                        offChain.add(offChainLeader(j, joints.get(j.leader())));
                        offChainIndex.put(j.leader(), off);
                    }
                    mimic = Mimic.offChain(off, j.multiplier(), j.offset());
                }
            }
            info.add(new JointInfo(j.name(), j.lower(), j.upper(), mimic));
        }
        return info;
    }

    /** The off-chain leader {@code leader} of {@code follower}, checked. */
    private OffChainJoint offChainLeader(Joint follower, Joint leader) {
        String what = "joint " + Names.quote(follower.name()) + " mimics " + Names.quote(follower.leader());
        if (leader == null) {
            throw fail("bad_mimic", what + ", which is not in the URDF");
        }
        if (!MOVING.contains(leader.type())) {
            throw fail(
                    "bad_mimic",
                    what + ", a " + Names.quote(leader.type()) + " joint that is not a moving "
                            + "joint of the chain; a leader off the chain must be revolute, continuous or prismatic");
        }
        if (leader.leader() != null) {
            throw fail(
                    "bad_mimic",
                    what + ", a joint off the chain which itself mimics " + Names.quote(leader.leader())
                            + "; a leader is never a follower");
        }
        JointType type = leader.type().equals("prismatic") ? JointType.PRISMATIC : JointType.REVOLUTE;
        return new OffChainJoint(leader.name(), type, leader.lower(), leader.upper());
    }

    /**
     * A rotation taking z to the unit vector {@code a}, as Eigen's
     * {@code Quaternion::FromTwoVectors(z, a)} computes it (so that C++ and Java export the
     * same joint frames), as a row-major 4x4 transform.
     */
    static double[] alignZ(double[] a) {
        double c = a[2];
        double x, y, w;
        if (c < -1 + 1e-12) {
            double ax = -a[1], ay = a[0], norm = Math.hypot(ax, ay);
            double w2 = (1 + Math.max(c, -1)) * 0.5, s = Math.sqrt(1 - w2);
            x = norm == 0 ? s : ax / norm * s;
            y = norm == 0 ? 0 : ay / norm * s;
            w = Math.sqrt(w2);
        } else {
            double s = Math.sqrt((1 + c) * 2);
            x = -a[1] / s;
            y = a[0] / s;
            w = s * 0.5;
        }
        double tx = 2 * x, ty = 2 * y;
        double twx = tx * w, twy = ty * w, txx = tx * x, txy = ty * x, tyy = ty * y;
        return new double[] {1 - tyy, txy, twy, 0, txy, 1 - txx, -twx, 0, -twy, twx, 1 - (txx + tyy), 0, 0, 0, 0, 1};
    }

    /**
     * The robot as URDF text (spec/CONVENTIONS.md, section 8): links {@code base_link}, one
     * link per chain joint (its joint frame) and {@code tool0}, and each off-chain leader as a
     * joint about z from {@code base_link} to a link {@code off_chain1}, {@code off_chain2}, ...,
     * which its followers' {@code <mimic>} names, the chain then hanging from {@code base_link}
     * by a fixed joint to a link {@code chain_base} (see {@link #chainMount}); revolute joints with a finite limit as
     * {@code revolute}, others as {@code continuous} unless a mimic couples them to a joint of
     * another kind; prismatic joints with their limits, {@link #NO_LIMIT} standing for a side
     * without one. The fixed joint to {@code tool0} is named apart from every joint. Every revolute or
     * prismatic joint's {@code <limit>} gives {@code effort} and {@code velocity} as
     * {@link #NO_LIMIT}, which urdfdom and Pinocchio require and diffkin does not read. Names
     * are escaped, so any name reads back. Read from {@code base_link} to {@code tool0} it
     * gives the same {@code T(q)} and Jacobians.
     *
     * @throws DiffkinException {@code unsupported_joint} for a screw joint
     */
    static String write(Robot robot) {
        double[] home = robot.chainFramesHome();
        List<JointInfo> info = robot.chainJointInfo();
        Set<String> limitedToNoLimit = coupledToAnotherKind(robot);
        Set<String> names = new HashSet<>();
        info.forEach(j -> names.add(j.name()));
        robot.offChain().forEach(j -> names.add(j.name()));
        String chainMount = chainMount(robot, names);
        String toolJoint = "tool0_fixed";
        for (int k = 1; names.contains(toolJoint); k++) {
            toolJoint = "tool0_fixed_" + k;
        }
        StringBuilder out = new StringBuilder("<?xml version=\"1.0\"?>\n<robot name=\"")
                .append(escape(robot.name().isEmpty() ? "robot" : robot.name()))
                .append("\">\n")
                .append("  <link name=\"base_link\"/>\n");
        String parent = "base_link";
        if (chainMount != null) {
            out.append("  <link name=\"chain_base\"/>\n  <joint name=\"")
                    .append(escape(chainMount))
                    .append(
                            "\" type=\"fixed\">\n    <parent link=\"base_link\"/>\n    <child link=\"chain_base\"/>\n  </joint>\n");
            parent = "chain_base";
        }
        double[] T_parent_w = SE3.identity(new double[16]);
        double[] origin = new double[16];
        for (int i = 0; i < robot.chainSize(); i++) {
            JointInfo j = info.get(i);
            if (robot.chainJointType(i) == JointType.SCREW) {
                throw new DiffkinException(
                        "unsupported_joint",
                        "joint " + Names.quote(j.name()) + ": a screw joint (pitch " + robot.chainJointPitch(i)
                                + " m/rad) has no URDF equivalent");
            }
            String child = "link" + (i + 1);
            SE3.multiply(T_parent_w, 0, home, 16 * i, origin, 0);
            out.append("  <link name=\"").append(child).append("\"/>\n");
            joint(
                    out,
                    j.name(),
                    robot.chainJointType(i),
                    j.lower(),
                    j.upper(),
                    limitedToNoLimit.contains(j.name()),
                    parent,
                    child,
                    origin(origin));
            if (j.mimic() != null) {
                out.append("    <mimic joint=\"")
                        .append(escape(robot.leaderName(j.mimic())))
                        .append("\" multiplier=\"")
                        .append(number(j.mimic().multiplier()))
                        .append("\" offset=\"")
                        .append(number(j.mimic().offset()))
                        .append("\"/>\n");
            }
            out.append("  </joint>\n");
            parent = child;
            SE3.inverse(Arrays.copyOfRange(home, 16 * i, 16 * i + 16), T_parent_w);
        }
        SE3.multiply(T_parent_w, 0, home, 16 * robot.chainSize(), origin, 0);
        out.append("  <link name=\"tool0\"/>\n  <joint name=\"")
                .append(escape(toolJoint))
                .append("\" type=\"fixed\">\n    <parent link=\"")
                .append(parent)
                .append("\"/>\n    <child link=\"tool0\"/>\n    ")
                .append(origin(origin))
                .append("\n  </joint>\n");
        List<OffChainJoint> offChain = robot.offChain();
        for (int l = 0; l < offChain.size(); l++) {
            OffChainJoint j = offChain.get(l);
            String child = "off_chain" + (l + 1);
            out.append("  <link name=\"").append(child).append("\"/>\n");
            joint(
                    out,
                    j.name(),
                    j.type(),
                    j.lower(),
                    j.upper(),
                    limitedToNoLimit.contains(j.name()),
                    "base_link",
                    child,
                    origin(SE3.identity(new double[16])));
            out.append("  </joint>\n");
        }
        return out.append("</robot>\n").toString();
    }

    /**
     * The name of the fixed joint from {@code base_link} to {@code chain_base} that the chain
     * hangs from when the robot has off-chain leaders (else null), added to {@code names}: the
     * greatest leader name in the byte order of UTF-8 and {@code _chain}, so that it sorts after
     * every leader. urdfdom and Pinocchio meet a link's children in that order of their joint
     * names, and Pinocchio refuses a follower met before its leader.
     */
    private static String chainMount(Robot robot, Set<String> names) {
        if (robot.offChain().isEmpty()) {
            return null;
        }
        byte[] greatest = new byte[0];
        for (OffChainJoint j : robot.offChain()) {
            byte[] name = j.name().getBytes(StandardCharsets.UTF_8);
            if (Arrays.compareUnsigned(name, greatest) > 0) {
                greatest = name;
            }
        }
        String mount = new String(greatest, StandardCharsets.UTF_8) + "_chain";
        while (names.contains(mount)) {
            mount += "_";
        }
        names.add(mount);
        return mount;
    }

    /**
     * The names of the revolute joints without limits that a leader and its followers couple to
     * a joint of another kind (prismatic, or limited): they are written as {@code revolute} with
     * limits of {@link #NO_LIMIT}, since Pinocchio couples only joints whose configurations have
     * the same size, and a continuous joint's has two entries (spec/CONVENTIONS.md, section 8).
     */
    private static Set<String> coupledToAnotherKind(Robot robot) {
        Map<String, Boolean> unlimitedRevolute = new HashMap<>();
        List<JointInfo> info = robot.chainJointInfo();
        for (int i = 0; i < robot.chainSize(); i++) {
            JointInfo j = info.get(i);
            unlimitedRevolute.put(
                    j.name(),
                    robot.chainJointType(i) == JointType.REVOLUTE
                            && !Double.isFinite(j.lower())
                            && !Double.isFinite(j.upper()));
        }
        for (OffChainJoint j : robot.offChain()) {
            unlimitedRevolute.put(
                    j.name(),
                    j.type() == JointType.REVOLUTE && !Double.isFinite(j.lower()) && !Double.isFinite(j.upper()));
        }
        Map<String, List<String>> groups = new LinkedHashMap<>();
        for (JointInfo j : info) {
            if (j.mimic() != null) {
                String leader = robot.leaderName(j.mimic());
                groups.computeIfAbsent(leader, name -> new ArrayList<>(List.of(name)))
                        .add(j.name());
            }
        }
        Set<String> out = new HashSet<>();
        for (List<String> members : groups.values()) {
            if (!members.stream().allMatch(unlimitedRevolute::get)) {
                members.stream().filter(unlimitedRevolute::get).forEach(out::add);
            }
        }
        return out;
    }

    /**
     * The start of a moving joint about z: {@code <joint>} with its name and type,
     * {@code <parent>}, {@code <child>}, {@code <origin>}, {@code <axis>} and, unless it is
     * continuous (a revolute joint without limits, not {@code coupled} to a joint of another
     * kind), {@code <limit>}, {@link #NO_LIMIT} standing for a side without one.
     */
    private static void joint(
            StringBuilder out,
            String name,
            JointType type,
            double lower,
            double upper,
            boolean coupled,
            String parent,
            String child,
            String origin) {
        String kind = type == JointType.PRISMATIC
                ? "prismatic"
                : coupled || Double.isFinite(lower) || Double.isFinite(upper) ? "revolute" : "continuous";
        out.append("  <joint name=\"")
                .append(escape(name))
                .append("\" type=\"")
                .append(kind)
                .append("\">\n    <parent link=\"")
                .append(parent)
                .append("\"/>\n    <child link=\"")
                .append(child)
                .append("\"/>\n    ")
                .append(origin)
                .append("\n    <axis xyz=\"0 0 1\"/>\n");
        if (!kind.equals("continuous")) {
            out.append("    <limit lower=\"")
                    .append(limit(lower))
                    .append("\" upper=\"")
                    .append(limit(upper))
                    .append("\" effort=\"")
                    .append(NO_LIMIT)
                    .append("\" velocity=\"")
                    .append(NO_LIMIT)
                    .append("\"/>\n");
        }
    }

    /** {@code <origin xyz rpy/>} of a transform, with the whole turn in yaw at gimbal lock. */
    private static String origin(double[] T) {
        double cosPitch = Math.hypot(T[0], T[4]);
        double pitch = Math.atan2(-T[8], cosPitch);
        boolean lock = cosPitch < 1e-12;
        double roll = lock ? 0 : Math.atan2(T[9], T[10]);
        double yaw = lock ? Math.atan2(-T[1], T[5]) : Math.atan2(T[4], T[0]);
        return "<origin xyz=\"" + number(T[3]) + " " + number(T[7]) + " " + number(T[11]) + "\" rpy=\"" + number(roll)
                + " " + number(pitch) + " " + number(yaw) + "\"/>";
    }

    /** The shortest decimal that reads back as {@code x}. */
    private static String number(double x) {
        return x == Math.rint(x) && Math.abs(x) < 1e15 ? Long.toString((long) x) : Double.toString(x);
    }

    /** A limit as written: the number, or {@link #NO_LIMIT} (signed) for an infinite one. */
    private static String limit(double x) {
        return Double.isInfinite(x) ? (x < 0 ? "-" : "") + NO_LIMIT : number(x);
    }

    /**
     * {@code s} for an XML attribute: {@code & < > " '} as entities, and tab, line feed and
     * carriage return as character references, which attribute-value normalisation would
     * otherwise turn into spaces.
     */
    private static String escape(String s) {
        StringBuilder out = new StringBuilder(s.length() + 16);
        for (int i = 0; i < s.length(); i++) {
            char c = s.charAt(i);
            switch (c) {
                case '&':
                    out.append("&amp;");
                    break;
                case '<':
                    out.append("&lt;");
                    break;
                case '>':
                    out.append("&gt;");
                    break;
                case '"':
                    out.append("&quot;");
                    break;
                case '\'':
                    out.append("&apos;");
                    break;
                case '\t':
                    out.append("&#9;");
                    break;
                case '\n':
                    out.append("&#10;");
                    break;
                case '\r':
                    out.append("&#13;");
                    break;
                default:
                    out.append(c);
            }
        }
        return out.toString();
    }
}
