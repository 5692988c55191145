package io.github.diffkin;

import static org.junit.jupiter.api.Assertions.assertEquals;
import static org.junit.jupiter.api.Assertions.assertTrue;

import com.fasterxml.jackson.databind.JsonNode;
import com.fasterxml.jackson.databind.ObjectMapper;
import java.io.IOException;
import java.nio.file.Path;
import java.util.ArrayList;
import java.util.Arrays;
import java.util.Collections;
import java.util.HashMap;
import java.util.List;
import java.util.Map;
import java.util.stream.Stream;
import org.junit.jupiter.api.DynamicTest;
import org.junit.jupiter.api.TestFactory;

/**
 * Accuracy at any length: chains of up to 100 000 identical modified DH rows against their
 * exact pose (spec/vectors/long/long_chain.json, {@code A^N} in mpmath at 40 digits): T within
 * the file's {@code T_abs}, its rotation rigid to {@code rigid}.
 */
class LongChainTest {
    private static final Path FILE = Fixtures.repo().resolve("spec/vectors/long/long_chain.json");

    @TestFactory
    Stream<DynamicTest> poseIsExactAndRigidAtAnyLength() throws IOException {
        JsonNode root = new ObjectMapper().readTree(FILE.toFile());
        assertEquals("diffkin-long-chain/1", root.path("schema").asText(), FILE + ": schema");
        double tol = root.get("tolerance").get("T_abs").doubleValue();
        double rigid = root.get("tolerance").get("rigid").doubleValue();
        List<DynamicTest> tests = new ArrayList<>();
        Map<JsonNode, Robot> chains = new HashMap<>(); // each chain built once for all its cases
        int longest = 0;
        for (JsonNode c : root.get("cases")) {
            longest = Math.max(longest, c.get("generate").get("joints").intValue());
            tests.add(DynamicTest.dynamicTest(
                    c.get("id").asText(),
                    () -> check(chains.computeIfAbsent(c.get("generate"), LongChainTest::chain), c, tol, rigid)));
        }
        assertEquals(100000, longest, "the longest chain");
        return tests.stream();
    }

    /** The chain a case's "generate" entry describes: that many copies of its one row. */
    private static Robot chain(JsonNode spec) {
        assertEquals("modified_dh_chain", spec.get("kind").asText(), "generate.kind");
        JsonNode row = spec.get("row");
        assertEquals("revolute", row.get("type").asText(), "generate.row.type");
        DHJoint joint = new DHJoint(
                JointType.REVOLUTE,
                row.get("a").doubleValue(),
                row.get("alpha").doubleValue(),
                row.get("d").doubleValue(),
                row.get("theta").doubleValue());
        return Robot.fromDh(
                Collections.nCopies(spec.get("joints").intValue(), joint), DHConvention.MODIFIED, null, null);
    }

    private static void check(Robot robot, JsonNode c, double tol, double rigid) {
        String id = c.get("id").asText();
        assertEquals("constant", c.get("q").get("rule").asText(), id + ": q.rule");
        double[] q = new double[robot.dof()];
        Arrays.fill(q, c.get("q").get("value").doubleValue());
        double[] T = robot.fk(q, robot.newWorkspace(), new double[16]);
        double[] expected = Fixtures.rowMajor(c.get("T"));
        double error = 0;
        for (int k = 0; k < 16; k++) {
            error = Math.max(error, Math.abs(T[k] - expected[k]));
        }
        assertTrue(error <= tol, id + ": |T - T_exact| = " + error + " > " + tol);
        double drift = 0; // max |R^T R - I|
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                double dot = T[i] * T[j] + T[4 + i] * T[4 + j] + T[8 + i] * T[8 + j];
                drift = Math.max(drift, Math.abs(dot - (i == j ? 1 : 0)));
            }
        }
        assertTrue(drift <= rigid, id + ": |R^T R - I| = " + drift + " > " + rigid);
    }
}
