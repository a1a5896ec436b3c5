# Regression (issue 13): a reach and a reach-stay in one local task (the stay's ATI [0,38]
# holds the until's deadline 16).  The inspection point is far, so least laxity took the
# stay first and missed the bay; the tour's window estimates take the bay first.
name: reach-and-stay
workspace: {box: [0, 0, 20, 12]}
tau: 0.1
robot: {start: [1, 1, 0], v: [-2, 2], omega: [-1, 1], radius: 0.1}
obstacles:
  - {box: [9, 3, 10, 9]}
regions:
  yard: {box: [4, 4, 8, 8]}
  bay: {box: [3, 0.5, 4, 1.5]}
  inspect: {box: [17.5, 9.5, 18.5, 10.5]}
spec: "(!yard U[0,16] bay) & F[0,32] G[0,6] inspect"
