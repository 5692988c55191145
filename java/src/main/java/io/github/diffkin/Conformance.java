package io.github.diffkin;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import com.fasterxml.jackson.databind.node.ArrayNode;
import com.fasterxml.jackson.databind.node.ObjectNode;
import java.io.IOException;
import java.io.PrintStream;
import java.nio.charset.StandardCharsets;
import java.util.Set;

/**
 * The conformance runner of spec/CONVENTIONS.md, section 11, run by {@code java/conformance}:
 * reads {@code {"model": <model object>, "q": [[q_1, ..., q_n], ...]}} on standard input and
 * writes {@code {"results": [{"T", "J_space", "J_body", "J_hybrid"}, ...]}} (order wv, nested
 * row-major lists) and exits 0, or writes {@code {"error": {"code", "message"}}} and exits 1.
 * A relative {@code urdf.path} resolves against the working directory.
 */
public final class Conformance {
    private static final ObjectMapper JSON = new ObjectMapper();
    private static final String SOURCE = "request";

    private Conformance() {
    }

    /** @param args none */
    public static void main(String[] args) throws IOException {
        String request = new String(System.in.readAllBytes(), StandardCharsets.UTF_8);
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
     * @param request the JSON request text
     * @return the response object
     * @throws DiffkinException for an invalid request, model or q
     */
    static ObjectNode respond(String request) {
        JsonNode root = ModelLoader.parse(request, SOURCE);
        Where where = Where.root(SOURCE);
        ModelLoader.requireObject(root, where, Set.of("model", "q"));
        Robot robot = ModelLoader.fromTree(ModelLoader.field(root, "model", where), where.at("model"), null);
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
        }
        return response;
    }

    private static double[] jointVector(JsonNode node, Where where, int n) {
        if (!node.isArray() || node.size() != n) {
            throw where.error("q_shape", "expected " + n + " joint values, got "
                    + (node.isArray() ? node.size() + " values" : ModelLoader.kind(node)));
        }
        double[] q = new double[n];
        for (int i = 0; i < n; i++) {
            q[i] = ModelLoader.number(node.get(i), where.index(i));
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
