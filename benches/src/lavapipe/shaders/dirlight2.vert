layout(location = 0) out vec4 FrontColor;

void tutorial_main()
{
	vec3 normal, lightDir;
	vec4 diffuse, ambient, globalAmbient, specular = vec4(0.0);
	float NdotL, NdotHV;

	normal = normalize(gl.NormalMatrix * Normal);
	lightDir = normalize(vec3(gl.LightSource0.position));
	NdotL = max(dot(normal, lightDir), 0.0);

	diffuse = gl.FrontMaterial.diffuse * gl.LightSource0.diffuse;
	ambient = gl.FrontMaterial.ambient * gl.LightSource0.ambient;
	globalAmbient = gl.LightModel.ambient * gl.FrontMaterial.ambient;

	if (NdotL > 0.0) {
		NdotHV = max(dot(normal, normalize(gl.LightSource0.halfVector.xyz)), 0.0);
		specular = gl.FrontMaterial.specular * gl.LightSource0.specular *
				pow(NdotHV, gl.FrontMaterial.shininess);
	}

	FrontColor = clamp_vertex_color(globalAmbient + NdotL * diffuse + ambient + specular);

	gl_Position = ftransform_gl();
}
