package io.github.diffkin;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.io.PrintStream;
import java.nio.charset.StandardCharsets;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.List;
import java.util.Set;

/**
 * The conformance runner of spec/CONVENTIONS.md, section 11, run by {@code spec/conformance/run java}:
 * reads {@code {"model": <model object>, "q": [[q_1, ..., q_n], ...]}} on standard input and
 * writes {@code {"results": [{"T", "J_space", "J_body", "J_hybrid"}, ...]}} (order wv, nested
 * row-major lists) and exits 0, or writes {@code {"error": {"code", "message"}}} and exits 1.
 * A request may also name frames on links (section 6.7),
 * {@code "frames": [{"link": name or index, "point": [3] or "X": 4x4}, ...]}; then every
 * result also holds {@code "frames": [{"T", "J_space", "J_body", "J_hybrid"}, ...]}, one per
 * frame in the order asked. A relative {@code urdf.path} resolves against the working directory.
 */
public final class Conformance {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final String SOURCE = "request";
    private static final Set<String> FRAME_FIELDS = Set.of("link", "point", "X");

    private Conformance() {}

    /** @param args none */
    public static void main(String[] args) throws IOException {
        byte[] request = System.in.readAllBytes();
        PrintStream out = new PrintStream(System.out, false, StandardCharsets.UTF_8);
        ObjectNode response;
        int status;
        try {
            response = respond(request);
            status = 0;
        } catch (DiffkinException e) {
            response = JSON.createObjectNode();
            response.putObject("error").put("code", e.code()).put("message", e.getMessage());
            status = 1;
        }
        out.println(JSON.writeValueAsString(response));
        out.flush();
        System.exit(status);
    }

    /**
     * @param request the request as it came on standard input
     * @return the response object
     * @throws DiffkinException {@code json_syntax} for bytes that are not UTF-8, and the codes
     *                          of {@link #respond(String)}
     */
    static ObjectNode respond(byte[] request) {
        return respond(ModelLoader.utf8(request, SOURCE, "json_syntax"));
    }

    /**
     * @param request the JSON request text: an object of {@code model}, {@code q} and
     *                optionally {@code frames}, read by the rules of spec/CONVENTIONS.md, section 8.1
     * @return the response object
     * @throws DiffkinException for an invalid request, model or q: {@code unknown_field} for
     *                          another key, {@code wrong_type} for a joint value that is not a
     *                          JSON number, {@code q_shape} for rows of the wrong length or
     *                          nested deeper, {@code out_of_range} for one beyond 1e100
     */
    static ObjectNode respond(String request) {
        JsonNode root = ModelLoader.parse(request, SOURCE);
        Where where = Where.root(SOURCE);
        ModelLoader.requireObject(root, where, Set.of("model", "q", "frames"));
        Robot robot = ModelLoader.fromTree(ModelLoader.field(root, "model", where), where.at("model"), null);
        List<FrameOnLink> frames = root.has("frames") ? frames(root.get("frames"), where.at("frames"), robot) : null;
        JsonNode qs = ModelLoader.field(root, "q", where);
        if (!qs.isArray()) {
            throw where.at("q").error("q_shape", "expected a list of joint vectors, got " + ModelLoader.kind(qs));
        }
        int n = robot.dof();
        Workspace ws = robot.newWorkspace();
        double[] T = new double[16];
        double[] J = new double[6 * n];
        ObjectNode response = JSON.createObjectNode();
        ArrayNode results = response.putArray("results");
        for (int k = 0; k < qs.size(); k++) {
            double[] q = jointVector(qs.get(k), where.at("q").index(k), n);
            ObjectNode result = results.addObject();
            put(result.putArray("T"), robot.fk(q, ws, T), 4, 4);
            put(result.putArray("J_space"), robot.jacobian(q, Frame.SPACE, Order.WV, ws, J), 6, n);
            put(result.putArray("J_body"), robot.jacobian(q, Frame.BODY, Order.WV, ws, J), 6, n);
            put(result.putArray("J_hybrid"), robot.jacobian(q, Frame.HYBRID, Order.WV, ws, J), 6, n);
            if (frames != null) {
                putFrames(result.putArray("frames"), robot, q, frames, ws);
            }
        }
        return response;
    }

    /** The poses and the three Jacobians of each frame, one object per frame. */
    private static void putFrames(ArrayNode out, Robot robot, double[] q, List<FrameOnLink> frames, Workspace ws) {
        int n = robot.dof(), count = frames.size();
        double[] T = new double[16 * count];
        double[][] J = new double[3][6 * n * count];
        Frame[] kinds = {Frame.SPACE, Frame.BODY, Frame.HYBRID};
        for (int k = 0; k < kinds.length; k++) {
            robot.jacobians(q, kinds[k], Order.WV, frames, ws, J[k], T);
        }
        for (int f = 0; f < count; f++) {
            ObjectNode frame = out.addObject();
            put(frame.putArray("T"), Arrays.copyOfRange(T, 16 * f, 16 * f + 16), 4, 4);
            put(frame.putArray("J_space"), Arrays.copyOfRange(J[0], 6 * n * f, 6 * n * (f + 1)), 6, n);
            put(frame.putArray("J_body"), Arrays.copyOfRange(J[1], 6 * n * f, 6 * n * (f + 1)), 6, n);
            put(frame.putArray("J_hybrid"), Arrays.copyOfRange(J[2], 6 * n * f, 6 * n * (f + 1)), 6, n);
        }
    }

    /**
     * The frame specs of a request: {@code link} a name of {@code robot.linkNames()} or
     * {@code robot.namedFrames()}, or an index into the link names; at most one of
     * {@code point} (3 numbers) and {@code X} (a rigid 4x4 transform) after it.
     */
    private static List<FrameOnLink> frames(JsonNode node, Where where, Robot robot) {
        ModelLoader.requireArray(node, where);
        List<FrameOnLink> frames = new ArrayList<>();
        for (int f = 0; f < node.size(); f++) {
            JsonNode spec = node.get(f);
            Where at = where.index(f);
            ModelLoader.requireObject(spec, at, FRAME_FIELDS);
            if (spec.has("point") && spec.has("X")) {
                throw at.error("wrong_type", "expected at most one of \"point\" and \"X\", got both");
            }
            JsonNode link = ModelLoader.field(spec, "link", at);
            double[] point = spec.has("point") ? ModelLoader.vector(spec.get("point"), at.at("point"), 3) : null;
            double[] X = spec.has("X") ? ModelLoader.matrix4(spec.get("X"), at.at("X")) : null;
            if (X != null) {
                Validation.rigid(X, at.at("X").toString());
            }
            frames.add(frame(robot, link, at.at("link"), point, X));
        }
        return frames;
    }

    private static FrameOnLink frame(Robot robot, JsonNode link, Where where, double[] point, double[] X) {
        if (link.isTextual()) {
            String name = link.textValue();
            try {
                return point != null ? robot.point(name, point) : X != null ? robot.frame(name, X) : robot.frame(name);
            } catch (DiffkinException e) {
                throw where.error(e.code(), e.getMessage());
            }
        }
        if (!link.isIntegralNumber()) {
            throw where.error(
                    "wrong_type", "expected a link name or an integer link index, got " + ModelLoader.kind(link));
        }
        if (!link.canConvertToInt() || link.intValue() < 0 || link.intValue() > robot.chainSize()) {
            throw where.error(
                    "out_of_range", "expected a link index in 0.." + robot.chainSize() + ", got " + link.asText());
        }
        int k = link.intValue();
        return point != null ? robot.point(k, point) : X != null ? robot.frame(k, X) : robot.frame(k);
    }

    /** One row of {@code q}: {@code n} JSON numbers, each at most {@link Validation#MAX_JOINT_VALUE} in magnitude. */
    private static double[] jointVector(JsonNode node, Where where, int n) {
        if (!node.isArray() || node.size() != n) {
            throw where.error(
                    "q_shape",
                    "expected " + n + " joint values, got "
                            + (node.isArray() ? node.size() + " values" : ModelLoader.kind(node)));
        }
        double[] q = new double[n];
        for (int i = 0; i < n; i++) {
            JsonNode value = node.get(i);
            if (value.isContainerNode()) {
                throw where.index(i)
                        .error(
                                "q_shape",
                                "expected a joint value, got " + ModelLoader.kind(value)
                                        + ": q is a list of lists of numbers");
            }
            q[i] = ModelLoader.number(value, where.index(i));
            if (Math.abs(q[i]) > Validation.MAX_JOINT_VALUE) {
                throw where.index(i)
                        .error("out_of_range", "expected a magnitude of at most 1e100, got " + value.asText());
            }
        }
        return q;
    }

    private static void put(ArrayNode rows, double[] matrix, int m, int n) {
        for (int i = 0; i < m; i++) {
            ArrayNode row = rows.addArray();
            for (int j = 0; j < n; j++) {
                row.add(matrix[n * i + j]);
            }
        }
    }
}
