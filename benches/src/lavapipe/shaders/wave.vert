void tutorial_main()
{
	vec4 v = vec4(Vertex);
	v.z = sin(5.0*v.x + gl.time*0.01)*0.25;
	gl_Position = gl.ModelViewProjectionMatrix * v;
}
